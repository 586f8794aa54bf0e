#pragma once
// The end of both binaries' main (app/front.cc, app/main.cc): parse, run
// the command's callback, and turn what it throws into a message and an
// exit code. Every agrl error is a base::Error that carries both (bad
// input: 2, with its message located; a failure: 1); a bad command line is
// 2; anything else is a failure.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "base/error.h"

namespace agrl::app {

inline int ParseAndRun(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;  // bad command line is bad input
  } catch (const base::Error& e) {
    std::cerr << e.Report() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << "agrl: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace agrl::app
