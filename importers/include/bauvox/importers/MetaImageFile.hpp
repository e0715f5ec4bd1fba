#pragma once

#include <filesystem>
#include <memory>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers {

/// Options for readMetaImage.
struct MetaImageReadOptions {
    /// Reports progress; returning false cancels with Cancelled.
    ProgressCallback progress;
};

/// Reads an ITK MetaImage volume: `.mhd` with its data in `ElementDataFile` (one file, `LIST` or a
/// numbered series), or `.mha` with the data after the header (`ElementDataFile = LOCAL`).
/// Honours NDims (2 or 3), DimSize, ElementType (MET_[U]CHAR, [U]SHORT, [U]INT, [U]LONG,
/// [U]LONG_LONG, FLOAT, DOUBLE), ElementSpacing (else ElementSize), Offset (or Origin/Position),
/// TransformMatrix (or Rotation/Orientation; axis vectors one after another), byte order
/// (ElementByteOrderMSB / BinaryDataByteOrderMSB), BinaryData = False (ASCII), CompressedData
/// (zlib), HeaderSize (also -1), ElementNumberOfChannels = 1.
/// @throws FileError naming the header or data file and what is wrong; Cancelled.
std::shared_ptr<Volume> readMetaImage(const std::filesystem::path& file, const MetaImageReadOptions& options = {});

}  // namespace bauvox::importers
