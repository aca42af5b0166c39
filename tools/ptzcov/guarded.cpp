#include "guarded.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

#include "ptzcov/cli/args.hpp"
#include "ptzcov/fields/field_error.hpp"
#include "ptzcov/render/render.hpp"
#include "ptzcov/scenario/scenario.hpp"

namespace ptzcov::cli {

std::string read_input_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw scenario::ScenarioError(path, std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw scenario::ScenarioError(path, "read error");
  return buffer.str();
}

int command_error(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "ptzcov %s: %s\n", command.c_str(), message.c_str());
  return 2;
}

int run_guarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    return command_error(command, std::string(e.what()) + " (see ptzcov " + command + " --help)");
  } catch (const fields::FieldError& e) {  // a scenario's, a scene's, a candidates file's
    return command_error(command, e.what());
  } catch (const render::RenderError& e) {
    return command_error(command, e.what());
  } catch (const std::invalid_argument& e) {
    return command_error(command, e.what());
  } catch (const std::bad_alloc&) {
    return command_error(command, "out of memory (lower the resolution or --max-cells)");
  } catch (const std::exception& e) {
    // Every input error above is typed; this is the net under them, never a crash.
    return command_error(command, std::string("internal error: ") + e.what());
  }
}

}  // namespace ptzcov::cli
