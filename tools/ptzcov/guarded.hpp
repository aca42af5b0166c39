// The offline commands' input and error contract: files read whole, every input error one line
// on stderr and exit 2.
#pragma once

#include <functional>
#include <string>

namespace ptzcov::cli {

// The file's bytes; a scenario::ScenarioError naming the path when it cannot be read.
std::string read_input_file(const std::string& path);

// "ptzcov COMMAND: MESSAGE" on stderr; returns 2.
int command_error(const std::string& command, const std::string& message);

// Runs `body` and turns what it throws into command_error: usage errors (with a pointer to
// --help), field errors of a scenario or scene, render errors, invalid arguments, memory, and
// anything else as an internal error, never a crash.
int run_guarded(const std::string& command, const std::function<int()>& body);

}  // namespace ptzcov::cli
