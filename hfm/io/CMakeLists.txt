# hfm::io: the hand-written JSON and command-line parsers, on their way out (issue 9).
target_sources(hfm PRIVATE
  json.cc)
