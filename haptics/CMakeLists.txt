# haptics/: master devices, position/force scaling, teleoperation controllers,
# safety, the fixed-rate loop thread, sessions and their recording file, and
# the slaves. Uses physics (the Nano Simulator slave), the C library's
# threads and, when installed, comedilib for the rig's master.
#   devices/  the master devices (1-DOF linear motor, virtual, Comedi, null)
#   control/  scaling, VI and FRS controllers, safety
#   loop/     the fixed-rate loop, its statistics, lock-free hand-overs
#   session/  the teleoperator, sessions, scenarios, recordings
#   slaves/   the slave interface and its implementations
# The Comedi backend (the real master through A/D and D/A) is compiled only
# when libcomedi-dev is present; otherwise a stub says it is not built.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(COMEDI QUIET IMPORTED_TARGET comedilib)
endif()
if(COMEDI_FOUND)
  set(_comedi_excluded haptics/devices/comedi_stub.cpp)
else()
  set(_comedi_excluded haptics/devices/comedi_device.cpp)
endif()

telenano_component(haptics
  DIRS haptics/devices haptics/control haptics/loop haptics/session haptics/slaves
  USES physics
  EXCLUDE ${_comedi_excluded})
find_package(Threads REQUIRED)
target_link_libraries(telenano_haptics PUBLIC Threads::Threads)
if(COMEDI_FOUND)
  target_link_libraries(telenano_haptics PRIVATE PkgConfig::COMEDI)
  target_compile_definitions(telenano_haptics PUBLIC TELENANO_HAVE_COMEDI=1)
  message(STATUS "telenano: Comedi backend for the master device: on (comedilib ${COMEDI_VERSION})")
else()
  message(STATUS "telenano: Comedi backend for the master device: off (libcomedi-dev not found)")
endif()

# haptics/link (component link): the network link and the delay-robust
# schemes (docs/network.md): wire format, ChaCha20-Poly1305 and HKDF from
# OpenSSL's libcrypto (Debian libssl-dev), the emulator, the schemes' two
# halves, the two ends, sockets, the server and the master's net slave.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
telenano_component(link DIRS haptics/link USES haptics physics)
target_link_libraries(telenano_link PRIVATE OpenSSL::Crypto)
