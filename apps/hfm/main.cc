// hfm: Sea King flight mechanics from the command line.
//   hfm trim   --aircraft FILE --speed-mps V     trim straight and level flight
//   hfm sweep  --aircraft FILE --out sweep.csv  trim from hover to high speed
//   hfm fly    --aircraft FILE --manoeuvre ...  fly a manoeuvre, CSV + PNG output
//   hfm fly    --aircraft FILE --trajectory descent --autopilot lqr   autopilot flight
//   hfm linearize --aircraft FILE --out m.json  linear model about a trim
//   hfm lqr    --model m.json [--weights w.toml] LQR gain for any linear model
// Exit codes: 0 success, 2 bad input (message names what and why), 3 trim not converged,
// 1 any other failure.
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.h"
#include "common/error.h"

int main(int argc, char** argv) {
  using namespace hfm;
  io::CommandSet set("hfm", "Helicopter flight mechanics (libhfm): trim, sweep, fly, linearize, lqr.");
  apps::DeclareTrim(set);
  apps::DeclareSweep(set);
  apps::DeclareFly(set);
  apps::DeclareLinearize(set);
  apps::DeclareLqr(set);
  try {
    const io::ParsedArgs args = set.Parse(argc, argv);
    if (args.help_requested()) {
      std::cout << args.help_text();
      return 0;
    }
    if (args.command() == "trim") return apps::RunTrim(args);
    if (args.command() == "sweep") return apps::RunSweep(args);
    if (args.command() == "fly") return apps::RunFly(args);
    if (args.command() == "linearize") return apps::RunLinearize(args);
    if (args.command() == "lqr") return apps::RunLqr(args);
    std::cerr << set.Usage();
    return 2;
  } catch (const common::InputError& e) {
    std::cerr << "hfm: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hfm: failed: " << e.what() << "\n";
    return 1;
  }
}
