# libFuzzer harnesses, one per parser (docs/fuzzing.md). Configured only with -DBAUVOX_FUZZ=ON,
# which needs clang; the top-level CMakeLists.txt then instruments every target with
# -fsanitize=fuzzer-no-link,address,undefined. Build them with `cmake --build DIR --target fuzzers`
# or run them all with scripts/fuzz.sh.
set(harnesses
    nrrd FuzzNrrd
    metaimage FuzzMetaImage
    vtk_legacy FuzzVtkLegacy
    vti FuzzVti
    raw_sidecar FuzzRawSidecar
    hdf5 FuzzHdf5
    vdb FuzzVdb
    ifc FuzzIfc
    scene_json FuzzSceneJson
    survey_json FuzzSurveyJson)
set(fuzz_targets)
list(LENGTH harnesses count)
math(EXPR last "${count} - 1")
foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET harnesses ${i} name)
    list(GET harnesses ${j} source)
    add_executable(fuzz_${name} ${source}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE bauvox::importers ZLIB::ZLIB bauvox_warnings)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    list(APPEND fuzz_targets fuzz_${name})
endforeach()

# Writes the binary seeds (HDF5, OpenVDB) with bauvox's own writers.
add_executable(fuzz_make_seeds MakeSeeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE bauvox::importers bauvox_warnings)

add_custom_target(fuzzers DEPENDS ${fuzz_targets} fuzz_make_seeds)
