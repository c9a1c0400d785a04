# libFuzzer targets, one per file reader and image decoder (`make fuzz`; CMake option
# TELENANO_FUZZ). The readers and what they use are compiled again here with
# coverage instrumentation and AddressSanitizer + UndefinedBehaviorSanitizer;
# the fuzzers link libFuzzer. Seed corpora are in corpus/<reader>/ (tiny files
# written by telenano's own writers), dictionaries in <reader>.dict.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TELENANO_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++-14 "
                      "-DCMAKE_C_COMPILER=clang-14 (Debian packages clang-14 libclang-rt-14-dev)")
endif()

set(TELENANO_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

file(GLOB _fuzz_io_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/physics/io/*.cpp)
set(_fuzz_core_sources height_map.cpp json.cpp utf8.cpp file_read.cpp file_write.cpp cleanup_on_signal.cpp)
list(TRANSFORM _fuzz_core_sources PREPEND ${CMAKE_SOURCE_DIR}/physics/core/)
add_library(telenano_io_fuzz STATIC ${_fuzz_io_sources} ${_fuzz_core_sources})
target_include_directories(telenano_io_fuzz PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(telenano_io_fuzz PUBLIC ${TELENANO_FUZZ_FLAGS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(telenano_io_fuzz PRIVATE telenano_warnings)

# The image codecs of app/edge, on the system's libpng and libtiff.
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
add_library(telenano_image_fuzz STATIC ${CMAKE_SOURCE_DIR}/app/edge/png_codec.cpp
                                       ${CMAKE_SOURCE_DIR}/app/edge/tiff_codec.cpp)
target_include_directories(telenano_image_fuzz PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(telenano_image_fuzz PUBLIC ${TELENANO_FUZZ_FLAGS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(telenano_image_fuzz PUBLIC telenano_io_fuzz PNG::PNG TIFF::TIFF PRIVATE telenano_warnings)

# The session-recording reader (haptics/session/recording.cpp alone: it uses core only).
add_library(telenano_tnrec_fuzz STATIC ${CMAKE_SOURCE_DIR}/haptics/session/recording.cpp
                                       ${CMAKE_SOURCE_DIR}/physics/core/utc_time.cpp)
target_include_directories(telenano_tnrec_fuzz PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(telenano_tnrec_fuzz PUBLIC ${TELENANO_FUZZ_FLAGS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(telenano_tnrec_fuzz PUBLIC telenano_io_fuzz PRIVATE telenano_warnings)

set(TELENANO_FUZZERS gwy gsf text_matrix json png tiff tnrec)
foreach(reader ${TELENANO_FUZZERS})
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${reader} PRIVATE telenano_io_fuzz telenano_warnings)
endforeach()
target_link_libraries(fuzz_png PRIVATE telenano_image_fuzz)
target_link_libraries(fuzz_tiff PRIVATE telenano_image_fuzz)
target_link_libraries(fuzz_tnrec PRIVATE telenano_tnrec_fuzz)

list(TRANSFORM TELENANO_FUZZERS PREPEND fuzz_ OUTPUT_VARIABLE _fuzz_targets)
add_custom_target(fuzz_all DEPENDS ${_fuzz_targets})
