#pragma once

// What the viewer's import dialog shows about a file before anything is imported: its kind and the
// parts a layer can show. Recognising a file may already open it with a library (an HDF5 file is
// opened to tell gprMax output and Fluent cases from plain volumes), so the survey runs in the
// reader process when reads go there (ReaderProcess.hpp): a file that crashes libhdf5 while it is
// only being looked at is an error in the dialog, not the end of the viewer.

#include <filesystem>
#include <string>
#include <vector>

#include "bauvox/importers/FileKind.hpp"

namespace bauvox::importers {

struct FileSurvey {
    /// The file's kind (classifyFile); nullptr when no kind recognises it.
    const FileKind* kind = nullptr;
    /// For a volume file: what a part is called in its format ("grid", "dataset", "array");
    /// empty when the format holds one volume (NRRD, MetaImage, raw) or the file is no volume.
    std::string selector;
    /// Grid names (a bauvox time series once, by its prefix), HDF5 dataset paths and numbered
    /// series groups, or VTK point-data arrays; the file's default volume first for HDF5.
    std::vector<std::string> parts;
    /// Why the parts could not be listed although the kind is known (a damaged header); empty else.
    std::string partsError;
};

/// Surveys @p file: classifies it and (@p listParts) lists a volume file's parts from its header,
/// without reading the voxels; in the reader process when readsInReaderProcess().
/// @throws FileError naming the file when it is missing, empty, claims a format its bytes lack, or
///         a library crashes on it (in the reader process).
FileSurvey surveyFile(const std::filesystem::path& file, bool listParts = true);

/// fileKindOf (a file of no kind is an error listing what bauvox reads), classified as surveyFile
/// does: in the reader process when reads go there. What `bauvox import` asks first.
const FileKind& surveyedKindOf(const std::filesystem::path& file);

}  // namespace bauvox::importers
