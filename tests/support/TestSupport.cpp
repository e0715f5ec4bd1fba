#include "TestSupport.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

namespace bauvox::test {

namespace fs = std::filesystem;

TempDir::TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            ("bauvox-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
}

fs::path sharedData(const std::string& relative) {
    const fs::path p = fs::path(BAUVOX_SHARED_DATA_DIR) / relative;
    EXPECT_TRUE(fs::exists(p)) << "missing shared sample file " << p
                               << " (../shared/data must be beside the repository)";
    return p;
}

fs::path writeFile(const fs::path& file, const std::string& bytes) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
    return file;
}

std::string readFile(const fs::path& file) {
    // Throws rather than returning "": a missing fixture (../shared not beside the checkout) then
    // fails the test with the file's name instead of feeding an empty buffer to code that divides
    // by its size or indexes into it.
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error("test::readFile: cannot open " + file.string());
    std::string bytes{std::istreambuf_iterator<char>(in), {}};
    if (in.bad()) throw std::runtime_error("test::readFile: cannot read " + file.string());
    return bytes;
}

std::shared_ptr<Volume> constantVolume(const Dims3& dims, float value, double spacing, const glm::dvec3& origin) {
    auto v = std::make_shared<Volume>(dims, ScalarType::Float32);
    for (float& x : v->mutableValues<float>()) x = value;
    v->setSpacing(glm::dvec3(spacing));
    v->setOrigin(origin);
    v->setName("constant");
    return v;
}

VolumeLayer probeLayer(const std::string& name, RenderMode mode, double rangeMin, double rangeMax) {
    VolumeLayer layer;
    layer.name = name;
    layer.file = name + ".vdb";
    layer.mode = mode;
    layer.valueRange = std::array<double, 2>{rangeMin, rangeMax};
    layer.transferFunction = TransferFunction({{0.0, {0, 0, 0}}, {1.0, {1, 1, 1}}}, {{0.0, 1.0}, {1.0, 1.0}});
    // Accumulation reads back the integral itself, not the automatic mean along the longest path.
    layer.accumulation.scale = 1.0;
    return layer;
}

SceneData makeScene(std::vector<VolumeLayer> layers, std::vector<std::shared_ptr<const Volume>> volumes,
                    std::shared_ptr<const Mesh> mesh, const glm::dvec3& eye, const glm::dvec3& target,
                    double stepSize, int size) {
    SceneData data;
    data.scene.volumes = std::move(layers);
    data.volumes = std::move(volumes);
    data.mesh = std::move(mesh);
    if (data.mesh) data.scene.model = ModelSettings{"mesh.obj", {}};
    Camera camera;
    camera.position = eye;
    camera.target = target;
    camera.up = std::abs(glm::normalize(target - eye).z) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    camera.fovYDegrees = 30.0;
    camera.nearPlane = 0.01;
    camera.farPlane = 100.0;
    data.scene.camera = camera;
    data.scene.render.width = size;
    data.scene.render.height = size;
    data.scene.render.stepSize = stepSize;
    data.scene.render.background = {0.0, 0.0, 0.0};
    return data;
}

ImageDifference compareImages(const Image& a, const Image& b) {
    ImageDifference d;
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    if (a.rgba.size() != b.rgba.size() || a.rgba.empty()) {
        d.meanAbs = 255.0;
        d.maxAbs = 255;
        d.fractionOver8 = 1.0;
        return d;
    }
    double sum = 0.0;
    std::size_t over = 0;
    const std::size_t pixels = a.rgba.size() / 4;
    for (std::size_t p = 0; p < pixels; ++p) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) {
            const int diff = std::abs(int(a.rgba[p * 4 + static_cast<std::size_t>(c)]) - int(b.rgba[p * 4 + static_cast<std::size_t>(c)]));
            sum += diff;
            worst = std::max(worst, diff);
        }
        d.maxAbs = std::max(d.maxAbs, worst);
        if (worst > 8) ++over;
    }
    d.meanAbs = sum / static_cast<double>(pixels * 3);
    d.fractionOver8 = static_cast<double>(over) / static_cast<double>(pixels);
    return d;
}

std::size_t distinctColours(const Image& image) {
    std::set<std::uint32_t> colours;
    for (std::size_t p = 0; p + 3 < image.rgba.size(); p += 4) {
        colours.insert(std::uint32_t(image.rgba[p]) << 16 | std::uint32_t(image.rgba[p + 1]) << 8 | image.rgba[p + 2]);
    }
    return colours.size();
}

double greyAt(const Image& image, int x, int y) {
    const std::uint8_t* p = image.pixel(x, y);
    return (p[0] + p[1] + p[2]) / (3.0 * 255.0);
}

namespace {
std::string quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}
std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}
}  // namespace

CommandResult runBauvox(const std::vector<std::string>& args) { return runProgram(BAUVOX_BINARY, args); }

CommandResult runProgram(const std::string& program, const std::vector<std::string>& args) {
    TempDir dir;
    std::string command = quote(program);
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on `" " + std::string`.
    for (const std::string& a : args) command.append(" ").append(quote(a));
    command.append(" >").append(quote((dir / "out").string())).append(" 2>").append(quote((dir / "err").string()));
    const int status = std::system(command.c_str());
    CommandResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir / "out");
    r.err = slurp(dir / "err");
    return r;
}

}  // namespace bauvox::test
