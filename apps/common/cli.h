// Generic command-line front end of every app:
//
//   APP [--print-parameters[=prm|json]] [--set "Subsection/Name=value"]... FILE.prm
//   APP --help
//
// Order of work: declare(prm); parse FILE (.prm, .json or .xml); apply the --set
// overrides in command-line order (so they win over FILE); then either print the
// parameters (--print-parameters; FILE is optional and, if given, the printed
// values are the effective ones) or call run(prm).
//
// Exit codes: 0 success (or run's return value); 1 error in FILE, in a --set
// argument or thrown by run (std::exception; nothing of run is called if FILE or
// --set is bad); 2 usage error (no FILE, unknown option).
// --print-parameters (=prm) is ParameterHandler::PRM output with an extra
// "# Allowed: <pattern description>" comment above every entry (PRM alone does not
// show the patterns); --print-parameters=json is ParameterHandler::JSON as is.
// Messages go to stderr as "APP: error in FILE: ...", "APP: error in --set ...: ..."
// or "APP: error: ...". deal.II exceptions are reported with print_info() (no
// stack trace).
//
// MPI: run_app does not initialise MPI; an MPI app constructs
// dealii::Utilities::MPI::MPI_InitFinalize in main() before calling run_app.
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <functional>
#include <string>

namespace app
{
  int run_app(int argc, char **argv, const std::string &app_name,
              const std::function<void(dealii::ParameterHandler &)> &declare,
              const std::function<int(dealii::ParameterHandler &)> &run);

  /// Applies one override "Sub/Sub/Name=value" (path split at '/') to prm, which
  /// must be at the top level. Throws std::invalid_argument with a clean message
  /// (unknown subsection or entry, or the value with the entry's allowed pattern).
  void apply_override(dealii::ParameterHandler &prm, const std::string &assignment);
} // namespace app
