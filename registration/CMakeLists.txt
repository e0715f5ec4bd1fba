# registration: control points -> transforms with residuals (Eigen). No GL, no Qt.
add_library(bauvox_registration STATIC
    src/ControlPointReader.cpp
    src/ControlPointRegistration.cpp
    src/Estimation.cpp
    src/Location.cpp
)
add_library(bauvox::registration ALIAS bauvox_registration)
target_include_directories(bauvox_registration PUBLIC include)
# Eigen is public: the estimators take and return Eigen matrices.
target_link_libraries(bauvox_registration
    PUBLIC bauvox::core Eigen3::Eigen
    PRIVATE bauvox_warnings)
