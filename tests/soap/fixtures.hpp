// Test helpers: read shared fixtures and render the agsh-onvif {{...}} template tags.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ptzcov::test {

inline std::filesystem::path shared_dir() {
  return PTZCOV_SHARED_DIR;
}
inline std::filesystem::path onvif_fixtures() {
  return shared_dir() / "fixtures" / "onvif";
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// doT templates: "{{? cond }}" / "{{?}}" open and close conditionals (rendered as true, i.e.
// kept), "{{= expr }}" interpolates. Interpolations become fixed loopback values.
inline std::string render_template(std::string s) {
  std::string out;
  std::size_t i = 0;
  while (i < s.size()) {
    const auto open = s.find("{{", i);
    if (open == std::string::npos) {
      out.append(s, i);
      break;
    }
    out.append(s, i, open - i);
    const auto close = s.find("}}", open);
    if (close == std::string::npos) break;
    const std::string tag = s.substr(open + 2, close - open - 2);
    if (!tag.empty() && tag[0] == '=') {
      if (tag.find("hostname") != std::string::npos)
        out += "127.0.0.1";
      else if (tag.find("port") != std::string::npos)
        out += "8080";
      else if (tag.find("Url") != std::string::npos)
        out += "/onvif/pull";
      else
        out += "2026-12-13T15:06:20.000Z";  // the Date expressions
    }
    i = close + 2;
  }
  return out;
}

inline std::string agsh(const std::string& name) {
  return render_template(read_file(onvif_fixtures() / "agsh-onvif" / name));
}

inline std::string bosch_response(int n) {
  char name[40];
  std::snprintf(name, sizeof name, "capture_%03d_response.xml", n);
  return read_file(onvif_fixtures() / "bosch-flexidome-5100i" / name);
}

}  // namespace ptzcov::test
