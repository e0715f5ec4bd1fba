#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "bauvox/core/Scene.hpp"

namespace bauvox {

/// The scene format version this build reads and writes ("bauvox_scene": 1).
inline constexpr int kSceneFormatVersion = 1;

/// Parses a scene document (docs/scene-format.md). Relative file paths are resolved against
/// @p baseDirectory. Unknown keys are errors, so a typo never silently falls back to a default.
/// @throws SceneError naming the JSON path and the reason: `volumes[1].mode: unknown mode "boundry"`.
Scene parseScene(std::string_view json, const std::filesystem::path& baseDirectory);

/// Serialises @p scene; file paths are written relative to @p baseDirectory where possible.
std::string sceneToJson(const Scene& scene, const std::filesystem::path& baseDirectory);

/// Parses a control-point document: the `registration` object of a scene layer on its own,
/// `{"model": "similarity", "control_points": [{"name": "A", "local": [x, y, z], "building": [x, y, z]}, ...]}`.
/// @throws SceneError naming the JSON path (too few points for the model, duplicate names, ...).
LayerRegistration parseRegistration(std::string_view json);

/// Serialises @p registration in the form parseRegistration reads.
std::string registrationToJson(const LayerRegistration& registration);

/// Reads and parses a scene file; paths in it are relative to its folder.
/// @throws FileError whose message is "FILE: JSON-PATH: reason".
Scene readSceneFile(const std::filesystem::path& file);

/// Writes @p scene to @p file atomically (written beside it, then renamed).
/// @throws FileError.
void writeSceneFile(const Scene& scene, const std::filesystem::path& file);

/// The colour-table file version this build reads and writes ("bauvox_colour_table": 1).
inline constexpr int kColourTableFormatVersion = 1;

/// Parses a colour-table document: `{"bauvox_colour_table": 1, "transfer_function": {...}}`, the
/// inner object exactly as a layer's `transfer_function` in a scene (docs/scene-format.md).
/// @throws SceneError naming the JSON path and the reason.
TransferFunction parseColourTable(std::string_view json);

/// Serialises @p tf as a colour-table document.
std::string colourTableToJson(const TransferFunction& tf);

/// Reads a colour-table file (the viewer's "save/load colour table").
/// @throws FileError whose message is "FILE: JSON-PATH: reason".
TransferFunction readColourTableFile(const std::filesystem::path& file);

/// Writes @p tf to @p file as a colour-table document, atomically. @throws FileError.
void writeColourTableFile(const TransferFunction& tf, const std::filesystem::path& file);

}  // namespace bauvox
