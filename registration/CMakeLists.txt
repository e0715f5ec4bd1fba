# registration: control points -> transforms with residuals (Eigen). No GL, no Qt.
# The estimators arrive with the measurement issue; the target exists so the layering is in place.
add_library(bauvox_registration INTERFACE)
add_library(bauvox::registration ALIAS bauvox_registration)
target_include_directories(bauvox_registration INTERFACE include)
target_link_libraries(bauvox_registration INTERFACE bauvox::core Eigen3::Eigen)
