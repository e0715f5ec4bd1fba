#pragma once

// Helpers shared by the test suites: temporary folders, the shared sample data, small synthetic
// volumes and scenes, image comparison and running the bauvox executable.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bauvox/core/Image.hpp"
#include "bauvox/core/Scene.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::test {

/// A fresh folder under the system temp directory, removed with everything in it on destruction.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const noexcept { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

/// ../shared/data/<relative>. The test fails (never skips) when the file is missing: CI has it.
std::filesystem::path sharedData(const std::string& relative);

/// Writes @p bytes to @p file (replacing it) and returns the path: fixtures for reader tests.
std::filesystem::path writeFile(const std::filesystem::path& file, const std::string& bytes);

/// The whole content of @p file. Throws std::runtime_error naming the file when it cannot be
/// opened or read (the test then fails with that message; gtest catches it).
std::string readFile(const std::filesystem::path& file);

/// A float32 volume of @p dims filled with @p value; spacing 1, origin 0 unless given.
std::shared_ptr<Volume> constantVolume(const Dims3& dims, float value, double spacing = 1.0,
                                       const glm::dvec3& origin = glm::dvec3(0.0));

/// A layer over @p volume in @p mode with a grayscale TF whose opacity is 1 everywhere, mapping
/// [rangeMin, rangeMax] to black..white, so a pixel's grey level reads back the mode's value
/// (accumulation scale 1: the integral).
VolumeLayer probeLayer(const std::string& name, RenderMode mode, double rangeMin, double rangeMax);

/// A scene of @p layers over @p volumes (and @p mesh, may be null), camera at @p eye looking at
/// @p target, black background, stepSize as given.
SceneData makeScene(std::vector<VolumeLayer> layers, std::vector<std::shared_ptr<const Volume>> volumes,
                    std::shared_ptr<const Mesh> mesh, const glm::dvec3& eye, const glm::dvec3& target,
                    double stepSize = 0.01, int size = 64);

/// Per-channel difference of two equally sized images, in 0..255 units.
struct ImageDifference {
    double meanAbs = 0.0;   ///< mean absolute difference over all pixels and RGB channels
    int maxAbs = 0;         ///< largest absolute channel difference
    double fractionOver8 = 0.0;  ///< share of pixels with a channel off by more than 8
};
ImageDifference compareImages(const Image& a, const Image& b);

/// Number of distinct RGB colours in @p image.
std::size_t distinctColours(const Image& image);

/// The grey level (mean of RGB, 0..1) of pixel (x, y), y from the top.
double greyAt(const Image& image, int x, int y);

/// Output of a finished child process.
struct CommandResult {
    int exitCode = -1;
    std::string out;
    std::string err;
};
/// Runs the bauvox executable with @p args (each quoted for the shell) and collects its output.
CommandResult runBauvox(const std::vector<std::string>& args);
/// Runs @p program (a path, or a name looked up on PATH) with @p args, as runBauvox.
CommandResult runProgram(const std::string& program, const std::vector<std::string>& args);

/// Lowers the volume memory limit for one test and restores the default afterwards.
class ScopedMemoryLimit {
public:
    explicit ScopedMemoryLimit(std::uint64_t bytes) { setVolumeMemoryLimit(bytes); }
    ~ScopedMemoryLimit() { setVolumeMemoryLimit(0); }
    ScopedMemoryLimit(const ScopedMemoryLimit&) = delete;
    ScopedMemoryLimit& operator=(const ScopedMemoryLimit&) = delete;
};

}  // namespace bauvox::test
