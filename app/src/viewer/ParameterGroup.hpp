#pragma once

#include <string>

#include <QString>

namespace bauvox::app {

/// The seed's parameter groups, each shown as one panel under the scene tree. Global groups apply
/// to the whole scene, layer groups to one volume layer ("Shader × air velocity" and its children).
enum class ParameterGroup {
    VolumeRendering,  ///< global step width, quality while interacting, background
    Light,            ///< light direction and strength
    Model,            ///< the building model's parts: shown or hidden, by storey or class
    ModelClipping,    ///< clip planes / box cutting the model
    Shader,           ///< a layer's mode and value range ("Shader × name")
    MinMax,           ///< a layer's subset box
    Surface,          ///< material and thresholds of the boundary modes
    Cuts,             ///< cross-section positions
    Location,         ///< position, rotation and scale of a layer
    Colour,           ///< transfer function, histogram and legend
    Condition,        ///< other layers' value ranges as conditions
    Registration,     ///< control points -> the layer's placement
};

/// True for the groups that belong to one volume layer.
constexpr bool isLayerGroup(ParameterGroup g) noexcept {
    return g != ParameterGroup::VolumeRendering && g != ParameterGroup::Light && g != ParameterGroup::Model &&
           g != ParameterGroup::ModelClipping;
}

/// The name of a group as the tree shows it ("Shader × air velocity" for Shader).
QString groupTitle(ParameterGroup group, const std::string& layerName = {});

}  // namespace bauvox::app
