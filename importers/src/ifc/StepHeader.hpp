#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace bauvox::importers::ifc {

/// What the header of an ISO-10303-21 (STEP physical file) says, checked before IFC++ sees the
/// bytes: IFC++ accepts almost anything and reports problems only as messages.
struct StepHeader {
    /// The first name in FILE_SCHEMA, upper case ("IFC2X3", "IFC4").
    std::string schema;
};

/// Checks that @p content is a complete STEP file with a schema IFC++ reads (IFC2X3 or IFC4).
/// @throws FileError naming @p file: not a STEP file (or a zipped / XML IFC), no FILE_SCHEMA, an
///         unsupported schema (the message names it), no DATA section, or truncated (no
///         END-ISO-10303-21 at the end).
StepHeader checkStepHeader(const std::filesystem::path& file, std::string_view content);

}  // namespace bauvox::importers::ifc
