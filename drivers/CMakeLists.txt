# Camera drivers: one subdirectory per component, each a target (the interface and calibration,
# SOAP, HTTP, the ONVIF and ISAPI clients, the ONVIF camera simulator, the in-process fake driver).
add_subdirectory(camera)
add_subdirectory(fake)
add_subdirectory(soap)
add_subdirectory(http)
add_subdirectory(vapix)
add_subdirectory(isapi)
add_subdirectory(onvif)
add_subdirectory(camsim)
