// The offline commands' error contract: every input error is one line on stderr and exit 2.
#pragma once

#include <functional>
#include <string>

namespace ptzcov::cli {

// "ptzcov COMMAND: MESSAGE" on stderr; returns 2.
int command_error(const std::string& command, const std::string& message);

// Runs `body` and turns what it throws into command_error: usage errors (with a pointer to
// --help), field errors of a scenario or scene, render errors, invalid arguments, memory, and
// anything else as an internal error, never a crash.
int run_guarded(const std::string& command, const std::function<int()>& body);

}  // namespace ptzcov::cli
