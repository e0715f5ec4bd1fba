#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/Scene.hpp"

namespace bauvox::app {

/// The command line was wrong (unknown option, missing argument). Exit code 2 and a usage hint.
class UsageError : public Error {
public:
    using Error::Error;
};

/// The arguments of one subcommand, consumed option by option; whatever is left at finish() is
/// either a positional argument or an unknown option (an error).
class Arguments {
public:
    explicit Arguments(std::vector<std::string> args) : args_(std::move(args)) {}

    /// True (and consumed) if `--name` is present.
    bool flag(std::string_view name);
    /// The value of `--name VALUE`, `--name=VALUE` or `-s VALUE` (short form @p shortName).
    /// @throws UsageError if the option is present without a value.
    std::optional<std::string> option(std::string_view name, std::string_view shortName = {});
    /// The remaining arguments, which must all be positional; expects exactly @p count of them.
    /// @throws UsageError naming the first unknown option or the count mismatch.
    std::vector<std::string> positionals(std::size_t count, std::string_view what);
    /// As positionals(count, what), for commands with optional positional arguments: expects
    /// between @p min and @p max of them.
    std::vector<std::string> positionals(std::size_t min, std::size_t max, std::string_view what);

private:
    std::vector<std::string> args_;
};

/// Parses "WxH" (e.g. "128x128"), each side 1..16384. @throws UsageError.
std::pair<int, int> parseSize(const std::string& text);

/// The GPU memory budget of brick pools in bytes: `--gpu-memory MB` (@p option: its text), else the
/// scene's render.gpu_memory_mb, else nullopt (the renderer's default: the driver's report).
/// @throws UsageError unless the option is a whole number of MiB in render.gpu_memory_mb's range.
std::optional<std::uint64_t> gpuMemoryBudget(const std::optional<std::string>& option, const Scene& scene);

}  // namespace bauvox::app
