#include "Arguments.hpp"

#include <algorithm>
#include <charconv>

#include "bauvox/core/SceneSchema.hpp"

namespace bauvox::app {

bool Arguments::flag(std::string_view name) {
    const std::string longForm = "--" + std::string(name);
    for (auto it = args_.begin(); it != args_.end(); ++it) {
        if (*it == longForm) {
            args_.erase(it);
            return true;
        }
    }
    return false;
}

std::optional<std::string> Arguments::option(std::string_view name, std::string_view shortName) {
    const std::string longForm = "--" + std::string(name);
    // Built with append: GCC 12 reports a false -Wrestrict on `"-" + std::string(...)`.
    std::string shortForm;
    if (!shortName.empty()) shortForm.append("-").append(shortName);
    for (auto it = args_.begin(); it != args_.end(); ++it) {
        if (it->rfind(longForm + "=", 0) == 0) {
            std::string value = it->substr(longForm.size() + 1);
            args_.erase(it);
            return value;
        }
        if (*it == longForm || (!shortForm.empty() && *it == shortForm)) {
            if (it + 1 == args_.end()) throw UsageError("option " + *it + " needs a value");
            std::string value = *(it + 1);
            args_.erase(it, it + 2);
            return value;
        }
    }
    return std::nullopt;
}

std::vector<std::string> Arguments::positionals(std::size_t count, std::string_view what) {
    for (const std::string& a : args_) {
        if (a.size() > 1 && a[0] == '-') throw UsageError("unknown option " + a);
    }
    if (args_.size() != count) {
        throw UsageError(args_.size() < count ? "missing " + std::string(what) : "unexpected argument " + args_[count]);
    }
    return args_;
}

std::vector<std::string> Arguments::positionals(std::size_t min, std::size_t max, std::string_view what) {
    const std::size_t count = std::clamp(args_.size(), min, max);
    return positionals(count, what);
}

std::pair<int, int> parseSize(const std::string& text) {
    const auto x = text.find('x');
    int w = 0, h = 0;
    const auto parse = [](std::string_view s, int& v) {
        auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        return ec == std::errc{} && p == s.data() + s.size() && v >= 1 && v <= 16384;
    };
    if (x == std::string::npos || !parse(std::string_view(text).substr(0, x), w) ||
        !parse(std::string_view(text).substr(x + 1), h)) {
        throw UsageError("--size wants WIDTHxHEIGHT with each side 1..16384, got \"" + text + "\"");
    }
    return {w, h};
}

std::optional<std::uint64_t> gpuMemoryBudget(const std::optional<std::string>& option, const Scene& scene) {
    constexpr std::uint64_t kMiB = 1024 * 1024;
    const auto& field = schema::kRenderGpuMemory;
    if (option) {
        long long mb = 0;
        auto [p, ec] = std::from_chars(option->data(), option->data() + option->size(), mb);
        if (ec != std::errc{} || p != option->data() + option->size() || mb < static_cast<long long>(field.min) ||
            mb > static_cast<long long>(field.max)) {
            throw UsageError("--gpu-memory wants a whole number of MiB, " + std::to_string(static_cast<long long>(field.min)) + ".." +
                             std::to_string(static_cast<long long>(field.max)) + ", got \"" + *option + "\"");
        }
        return static_cast<std::uint64_t>(mb) * kMiB;
    }
    if (scene.render.gpuMemoryMb) return static_cast<std::uint64_t>(*scene.render.gpuMemoryMb) * kMiB;
    return std::nullopt;
}

}  // namespace bauvox::app
