#include "bauvox/importers/SceneLoader.hpp"

#include <memory>
#include <optional>
#include <string>

#include "bauvox/core/DerivedLayers.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/MeshImporter.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "bauvox/registration/ControlPointRegistration.hpp"
#include "bauvox/registration/RegistrationError.hpp"

namespace bauvox::importers {

SceneData loadSceneData(const Scene& scene, const ProgressCallback& progress) {
    SceneData data;
    data.scene = scene;
    const double steps = 1.0 + static_cast<double>(scene.volumes.size());
    if (scene.model) {
        Mesh mesh = loadMesh(scene.model->file, {.upAxis = std::nullopt, .progress = {}});
        for (MeshPart& part : mesh.parts) {
            if (partMatchesAny(part, scene.model->hiddenParts)) part.visible = false;
        }
        data.mesh = std::make_shared<const Mesh>(std::move(mesh));
    }
    reportProgress(progress, 1.0 / steps, "loading");
    for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
        const VolumeLayer& layer = scene.volumes[i];
        if (layer.derived()) {
            // Evaluated below, once every file layer is loaded.
            data.volumes.push_back(nullptr);
            data.placements.push_back(std::nullopt);
            continue;
        }
        auto volume = readVolume(layer.file, {.grid = layer.grid, .timeStep = std::nullopt, .progress = {}});
        if (layer.time.frozenStep && *layer.time.frozenStep >= volume->timeStepCount()) {
            throw FileError(layer.file, "layer " + quoteForMessage(layer.name) + " is frozen at time step " +
                                            std::to_string(*layer.time.frozenStep) + " but the volume has " +
                                            std::to_string(volume->timeStepCount()));
        }
        std::optional<glm::dmat4> placement;
        if (layer.registration) {
            // The control points place the volume in place of the file's own transform (which
            // stays as read: resolveLayer applies the placement).
            try {
                placement = registration::estimateLocalToBuilding(*layer.registration);
            } catch (const registration::RegistrationError& e) {
                throw SceneError("volumes[" + std::to_string(i) + "].registration", e.what());
            }
        }
        data.volumes.push_back(std::move(volume));
        data.placements.push_back(placement);
        reportProgress(progress, static_cast<double>(i + 2) / steps, "loading");
    }
    evaluateDerivedLayers(data);
    return data;
}

SceneData loadSceneFile(const std::filesystem::path& file, const ProgressCallback& progress) {
    Scene scene = readSceneFile(file);
    try {
        return loadSceneData(scene, progress);
    } catch (const SceneError& e) {
        throw FileError(file, e.what());
    }
}

}  // namespace bauvox::importers
