// The vendor personalities' scene checks: a VAPIX or ISAPI camera's native units are fixed by
// its protocol, so the scene's native ranges must be those units (errors name the field).
#pragma once

#include <string>

#include "ptzcov/camsim/scene.hpp"

namespace ptzcov::camsim {

void check_vapix_camera(const SimCamera& camera, const std::string& where);
void check_isapi_camera(const SimCamera& camera, const std::string& where);

}  // namespace ptzcov::camsim
