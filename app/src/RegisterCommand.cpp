#include <cstdio>
#include <filesystem>

#include "Arguments.hpp"
#include "Commands.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "bauvox/registration/ControlPointReader.hpp"
#include "bauvox/registration/ControlPointRegistration.hpp"
#include "bauvox/registration/GlmConversion.hpp"
#include "bauvox/registration/Location.hpp"
#include "bauvox/registration/RegistrationError.hpp"

namespace bauvox::app {

namespace {

constexpr const char* kRegisterHelp = R"(usage: bauvox register [VOLUME] --points CP.csv [--model M] [-o OUT.vdb] [--json]

Estimates the local -> building transform from control points (pairs of local and building
coordinates), prints each point's residual, its leave-one-out residual and whether it looks
mis-picked, and with a VOLUME writes it registered to OUT.vdb (the estimate replaces the file's
own transform).

  --points FILE          control points: CSV with the header name,local_x,local_y,local_z,
                         building_x,building_y,building_z (extra columns ignored), or JSON
  --model M              rigid, similarity (default, or the JSON file's) or affine (>= 4 points, not coplanar)
  -o, --output FILE      the registered .vdb (needs VOLUME)
  --grid NAME            the grid of VOLUME (default: the first)
  --json                 print one JSON object instead of the table:
                         {"model":..,"matrix":[16, row-major],"scale":..,"rms":..,"residuals":[..]}
manual "Location" adjustment, applied after the estimate (about the volume's centre):
  --offset X,Y,Z         shift in building metres
  --rotate RX,RY,RZ      degrees about the building axes (X, then Y, then Z)
  --scale S              uniform scale
)";

glm::dvec3 parseVector(const std::string& text, const char* option) {
    const auto parts = delimited::splitFields(text, ',');
    glm::dvec3 v{0.0};
    bool ok = parts.size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) {
        const auto n = delimited::parseNumber(parts[i]);
        ok = n.has_value();
        if (ok) v[static_cast<int>(i)] = *n;
    }
    if (!ok) throw UsageError(std::string(option) + " wants three numbers X,Y,Z, got \"" + text + "\"");
    return v;
}

}  // namespace

int runRegister(std::vector<std::string> raw) {
    Arguments args(std::move(raw));
    if (args.flag("help")) {
        std::fputs(kRegisterHelp, stdout);
        return 0;
    }
    const auto pointsFile = args.option("points");
    const auto modelName = args.option("model");
    const auto output = args.option("output", "o");
    const auto grid = args.option("grid");
    const bool json = args.flag("json");
    registration::Location location;
    bool adjusted = false;
    if (auto v = args.option("offset")) {
        location.translation = parseVector(*v, "--offset");
        adjusted = true;
    }
    if (auto v = args.option("rotate")) {
        location.rotationDegrees = parseVector(*v, "--rotate");
        adjusted = true;
    }
    if (auto v = args.option("scale")) {
        const auto s = delimited::parseNumber(*v);
        if (!s || !(*s > 0.0)) throw UsageError("--scale wants a positive number, got \"" + *v + "\"");
        location.scale = *s;
        adjusted = true;
    }
    const auto positional = args.positionals(0, 1, "VOLUME argument");
    if (!pointsFile) throw UsageError("missing --points CP.csv");
    if (output && positional.empty()) throw UsageError("-o needs a VOLUME to register");
    if (!output && !positional.empty()) throw UsageError("missing -o OUT.vdb for the registered volume");
    std::optional<RegistrationModel> model;
    if (modelName) {
        model = registrationModelFromName(*modelName);
        if (!model) throw UsageError("--model is rigid, similarity or affine, got \"" + *modelName + "\"");
    }

    const registration::ControlPointFile file = registration::readControlPoints(*pointsFile);
    const RegistrationModel chosen = model.value_or(file.model.value_or(RegistrationModel::Similarity));
    registration::RegistrationResult result;
    try {
        result = registration::registerControlPoints(file.points, chosen);
    } catch (const registration::RegistrationError& e) {
        throw FileError(*pointsFile, e.what());
    }

    if (!positional.empty()) {
        auto volume = importers::readVolume(positional[0], {.grid = grid.value_or(""), .timeStep = std::nullopt, .progress = {}});
        glm::dmat4 placed = registration::toGlm(result.matrix);
        if (adjusted) {
            volume->setLocalToBuilding(placed);
            location.pivot = volume->buildingBounds().center();
            placed = registration::composeLocation(location, placed);
        }
        volume->setLocalToBuilding(placed);
        const Volume* volumes[] = {volume.get()};
        importers::writeVdb(*output, volumes, std::filesystem::absolute(positional[0]).string());
        if (adjusted) result.matrix = registration::toEigen(placed);
    }
    if (json) {
        std::printf("%s\n", registration::registrationResultJson(result).c_str());
    } else {
        std::fputs(registration::residualTable(result).c_str(), stdout);
        if (adjusted) std::printf("with the manual location adjustment, the matrix (local -> building) is the estimate followed by it\n");
    }
    for (const auto& p : result.points) {
        if (p.suspect) {
            std::fprintf(stderr, "bauvox: warning: control point \"%s\" fits far worse than the others (leave-one-out %.4f m): likely mis-picked\n",
                         p.name.c_str(), p.leaveOneOut);
        }
    }
    if (output) std::fprintf(stderr, "bauvox: wrote %s\n", std::filesystem::absolute(*output).string().c_str());
    return 0;
}

}  // namespace bauvox::app
