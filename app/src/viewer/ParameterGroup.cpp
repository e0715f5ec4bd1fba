#include "viewer/ParameterGroup.hpp"

#include <QCoreApplication>

namespace bauvox::app {

QString groupTitle(ParameterGroup group, const std::string& layerName) {
    const auto tr = [](const char* text) { return QCoreApplication::translate("ParameterGroup", text); };
    switch (group) {
        case ParameterGroup::VolumeRendering: return tr("Volume Rendering");
        case ParameterGroup::Light: return tr("Light");
        case ParameterGroup::Model: return tr("Model");
        case ParameterGroup::ModelClipping: return tr("Model Clipping");
        case ParameterGroup::Shader: return tr("Shader × %1").arg(QString::fromStdString(layerName));
        case ParameterGroup::MinMax: return tr("Min Max");
        case ParameterGroup::Surface: return tr("Surface");
        case ParameterGroup::Cuts: return tr("Cuts");
        case ParameterGroup::Location: return tr("Location");
        case ParameterGroup::Colour: return tr("Colour");
        case ParameterGroup::Condition: return tr("Condition");
        case ParameterGroup::Registration: return tr("Registration");
    }
    return {};
}

}  // namespace bauvox::app
