# Writes OUT, a C++ file defining ptzcov::api::openapi_document() as the bytes of IN.
file(READ "${IN}" _hex HEX)
string(LENGTH "${_hex}" _len)
math(EXPR _size "${_len} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," _bytes "${_hex}")
# Break the one long line every 32 bytes so that compiler diagnostics stay readable.
string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){32})" "\\1\n" _bytes "${_bytes}")
file(WRITE "${OUT}.tmp"
"// Generated from api/openapi.json by api/cmake/embed_openapi.cmake. Do not edit.
#include \"ptzcov/api/routes.hpp\"

namespace ptzcov::api {
namespace {
// unsigned: the document may hold UTF-8 bytes above 0x7f.
const unsigned char kDocument[] = {
${_bytes}
0};
}  // namespace

std::string_view openapi_document() noexcept {
  return {reinterpret_cast<const char*>(kDocument), ${_size}};
}

}  // namespace ptzcov::api
")
# Only touch OUT when it changed, so that an unchanged document recompiles nothing.
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
