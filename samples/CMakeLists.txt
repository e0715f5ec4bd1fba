# samples: the generators of the bundled sample scenes (deterministic, written through the real
# model and volume writers).
add_library(bauvox_samples STATIC
    src/ConcreteSpecimen.cpp
    src/DaylitHouse.cpp
    src/IfcWriter.cpp
    src/ObjWriter.cpp
    src/VentilatedRoom.cpp
)
add_library(bauvox::samples ALIAS bauvox_samples)
target_include_directories(bauvox_samples PUBLIC include)
target_link_libraries(bauvox_samples
    PUBLIC bauvox::core
    PRIVATE bauvox::importers bauvox::registration bauvox_warnings)
