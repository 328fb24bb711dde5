# hfm::linear: linear models (state space about a trim point), their files and modes;
# finite-difference linearisation of the vehicle. json_support: the JSON helpers (nlohmann) of
# the linear-model and LQR result files.
target_sources(hfm PRIVATE
  json_support.cc
  linear_model.cc
  linearize.cc)
