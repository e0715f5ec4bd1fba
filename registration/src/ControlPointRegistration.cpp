#include "bauvox/registration/ControlPointRegistration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "bauvox/core/MessageText.hpp"
#include "bauvox/registration/Estimation.hpp"
#include "bauvox/registration/GlmConversion.hpp"
#include "bauvox/registration/RegistrationError.hpp"

namespace bauvox::registration {

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    if (v.size() % 2 == 1) return *mid;
    return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

/// The residual of point @p left under the transform fitted to every other point; NaN when the
/// others cannot determine the model.
double leaveOneOut(const Eigen::Matrix3Xd& local, const Eigen::Matrix3Xd& building, Eigen::Index left,
                   RegistrationModel model) {
    const Eigen::Index n = local.cols();
    if (n - 1 < static_cast<Eigen::Index>(minimumControlPoints(model))) return std::numeric_limits<double>::quiet_NaN();
    Eigen::Matrix3Xd l(3, n - 1), b(3, n - 1);
    for (Eigen::Index i = 0, j = 0; i < n; ++i) {
        if (i == left) continue;
        l.col(j) = local.col(i);
        b.col(j) = building.col(i);
        ++j;
    }
    try {
        const Eigen::Matrix4d m = estimateTransform(l, b, model);
        const Eigen::Vector3d mapped = m.topLeftCorner<3, 3>() * local.col(left) + m.topRightCorner<3, 1>();
        return (mapped - building.col(left)).norm();
    } catch (const RegistrationError&) {
        return std::numeric_limits<double>::quiet_NaN();  // without this point the rest is degenerate
    }
}

}  // namespace

void toMatrices(std::span<const ControlPoint> points, Eigen::Matrix3Xd& local, Eigen::Matrix3Xd& building) {
    const auto n = static_cast<Eigen::Index>(points.size());
    local.resize(3, n);
    building.resize(3, n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const ControlPoint& p = points[static_cast<std::size_t>(i)];
        local.col(i) << p.local.x, p.local.y, p.local.z;
        building.col(i) << p.building.x, p.building.y, p.building.z;
    }
}

glm::dmat4 estimateLocalToBuilding(const LayerRegistration& registration) {
    Eigen::Matrix3Xd local, building;
    toMatrices(registration.points, local, building);
    return toGlm(estimateTransform(local, building, registration.model));
}

RegistrationResult registerControlPoints(std::span<const ControlPoint> points, RegistrationModel model,
                                         const RegistrationOptions& options) {
    std::set<std::string> names;
    for (const ControlPoint& p : points) {
        if (p.name.empty()) throw RegistrationError("a control point has no name");
        if (!names.insert(p.name).second) throw RegistrationError("control point " + quoteForMessage(p.name) + " is given twice");
    }
    Eigen::Matrix3Xd local, building;
    toMatrices(points, local, building);

    RegistrationResult result;
    result.model = model;
    result.matrix = estimateTransform(local, building, model);
    result.scale = transformScale(result.matrix);
    const Eigen::Matrix3Xd mapped =
        (result.matrix.topLeftCorner<3, 3>() * local).colwise() + result.matrix.topRightCorner<3, 1>();
    const Eigen::VectorXd r = residuals(result.matrix, local, building);
    result.rms = rootMeanSquare(r);
    result.maxResidual = r.size() ? r.maxCoeff() : 0.0;

    std::vector<double> loo(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) loo[i] = leaveOneOut(local, building, static_cast<Eigen::Index>(i), model);

    // Leave-one-out residuals of exact data are rounding noise; a point is only suspect above a
    // floor of a micrometre per metre of the building-side extent.
    const double extent = (building.rowwise().maxCoeff() - building.rowwise().minCoeff()).norm();
    const double floor = 1e-6 * std::max(extent, 1e-3);
    for (std::size_t i = 0; i < points.size(); ++i) {
        PointResidual p;
        p.name = points[i].name;
        p.error = mapped.col(static_cast<Eigen::Index>(i)) - building.col(static_cast<Eigen::Index>(i));
        p.residual = r[static_cast<Eigen::Index>(i)];
        p.leaveOneOut = loo[i];
        std::vector<double> others;
        for (std::size_t j = 0; j < loo.size(); ++j) {
            if (j != i && std::isfinite(loo[j])) others.push_back(loo[j]);
        }
        if (std::isfinite(loo[i]) && others.size() >= 2) {
            const double typical = median(others);
            p.suspect = loo[i] > floor && loo[i] > options.suspectFactor * typical;
        }
        result.points.push_back(std::move(p));
    }
    return result;
}

std::string registrationResultJson(const RegistrationResult& result) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    out["model"] = std::string(registrationModelName(result.model));
    nlohmann::ordered_json matrix = nlohmann::ordered_json::array();
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) matrix.push_back(result.matrix(r, c));
    }
    out["matrix"] = matrix;
    out["scale"] = result.scale;
    out["rms"] = result.rms;
    out["max_residual"] = result.maxResidual;
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const PointResidual& p : result.points) {
        nlohmann::ordered_json e = nlohmann::ordered_json::object();
        e["name"] = p.name;
        e["residual"] = p.residual;
        e["leave_one_out"] = std::isfinite(p.leaveOneOut) ? nlohmann::ordered_json(p.leaveOneOut) : nlohmann::ordered_json();
        e["suspect"] = p.suspect;
        e["error"] = {p.error.x(), p.error.y(), p.error.z()};
        list.push_back(e);
    }
    out["residuals"] = list;
    return out.dump();
}

std::string residualTable(const RegistrationResult& result) {
    std::size_t width = 4;
    for (const PointResidual& p : result.points) width = std::max(width, p.name.size());
    std::string text;
    char line[256];
    std::snprintf(line, sizeof line, "%-*s %12s %12s %12s %12s %14s\n", static_cast<int>(width), "name", "dx [m]",
                  "dy [m]", "dz [m]", "residual [m]", "leave-1-out [m]");
    text += line;
    for (const PointResidual& p : result.points) {
        char loo[32];
        if (std::isfinite(p.leaveOneOut)) std::snprintf(loo, sizeof loo, "%.6f", p.leaveOneOut);
        else std::snprintf(loo, sizeof loo, "-");
        std::snprintf(line, sizeof line, "%-*s %12.6f %12.6f %12.6f %12.6f %14s%s\n", static_cast<int>(width),
                      p.name.c_str(), p.error.x(), p.error.y(), p.error.z(), p.residual, loo,
                      p.suspect ? "  SUSPECT: likely mis-picked" : "");
        text += line;
    }
    std::snprintf(line, sizeof line, "model %s, %zu points: RMS %.6f m, largest %.6f m, scale %.9g\n",
                  std::string(registrationModelName(result.model)).c_str(), result.points.size(), result.rms,
                  result.maxResidual, result.scale);
    text += line;
    return text;
}

}  // namespace bauvox::registration
