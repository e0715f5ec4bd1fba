#pragma once

// Pieces shared by the legacy and the XML VTK readers: choosing an array and turning its
// (possibly multi-component) tuples into one value per point.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bauvox/importers/VtkFile.hpp"
#include "io/SampleType.hpp"

namespace bauvox::importers::detail {

/// `name` or `name[k]`.
struct ArraySelection {
    std::string name;
    /// -1: the whole array (its magnitude if it has several components).
    int component = -1;
};

/// Parses `name` / `name[k]` (k a small non-negative integer).
ArraySelection parseArraySelection(std::string_view text);

/// Index of the array @p selection names in @p arrays, checked against its component count;
/// @p defaultIndex when the selection is empty. @throws FileError listing the arrays.
std::size_t chooseArray(const std::filesystem::path& file, const std::vector<VtkArrayInfo>& arrays,
                        const ArraySelection& selection, std::size_t defaultIndex);

/// The volume type of a reduced (magnitude or single component, or resampled) array: float64 for
/// 32- and 64-bit integer and float64 sources, float32 otherwise.
ScalarType reducedType(io::SampleType type) noexcept;

/// Folds a stream of tuple components into one value per tuple: the magnitude of all components,
/// or one of them.
class TupleReducer {
public:
    /// @p out receives one value per tuple; @p component -1 for the magnitude.
    TupleReducer(int components, int component, std::span<double> out) noexcept
        : components_(components), component_(component), out_(out) {}

    void push(double v) noexcept {
        if (component_ < 0) {
            sum_ += components_ == 1 ? v : v * v;
        } else if (current_ == component_) {
            sum_ = v;
        }
        if (++current_ == components_) {
            if (tuple_ < out_.size()) out_[tuple_] = (component_ < 0 && components_ > 1) ? std::sqrt(sum_) : sum_;
            ++tuple_;
            current_ = 0;
            sum_ = 0.0;
        }
    }

private:
    int components_;
    int component_;
    std::span<double> out_;
    int current_ = 0;
    double sum_ = 0.0;
    std::size_t tuple_ = 0;
};

/// The point-data arrays of a legacy file / of a VTK XML ImageData file. @throws FileError.
std::vector<VtkArrayInfo> listLegacyArrays(const std::filesystem::path& file);
std::vector<VtkArrayInfo> listVtiArrays(const std::filesystem::path& file);

/// Decodes @p count values of @p type stored in @p bytes (byte order @p order) and pushes each.
void pushBinaryValues(std::span<const std::byte> bytes, io::SampleType type, io::Endian order, std::uint64_t count,
                      TupleReducer& reducer);

}  // namespace bauvox::importers::detail
