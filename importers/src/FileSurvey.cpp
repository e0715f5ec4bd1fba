#include "bauvox/importers/FileSurvey.hpp"

#include <algorithm>

#include "bauvox/core/Error.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/ReaderProtocol.hpp"
#include "bauvox/importers/VolumeImporter.hpp"
#include "reader/ReaderJobs.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

/// The parts of volume file @p file one layer can show (FileSurvey::parts), into @p survey.
void listVolumeParts(const fs::path& file, FileSurvey& survey) {
    const VolumeImporter& importer = volumeImporterFor(file);
    survey.selector = std::string(importer.selector());
    if (survey.selector.empty()) return;
    const VolumeFileContents contents = importer.contents(file);
    const auto add = [&](const std::string& name) {
        if (!name.empty() && std::find(survey.parts.begin(), survey.parts.end(), name) == survey.parts.end()) survey.parts.push_back(name);
    };
    for (const VdbGridInfo& g : contents.grids) {
        // A bauvox time series (name.t0000, ...) is one volume named after its prefix.
        add(g.timeStep >= 0 ? g.name.substr(0, g.name.rfind(".t")) : g.name);
    }
    if (contents.hdf5) {
        const Hdf5Tree& tree = *contents.hdf5;
        add(tree.defaultVolume);
        std::vector<std::string> inSeries;
        for (const Hdf5Series& series : tree.series) {
            add(series.group);
            for (const std::string& step : series.steps) inSeries.push_back(series.group + (series.group.ends_with('/') ? "" : "/") + step);
        }
        for (const Hdf5Dataset& d : tree.datasets) {
            // Numeric datasets of two or more axes read as volumes; a series' steps come with it.
            if (!d.numeric || d.shape.size() < 2) continue;
            if (std::find(inSeries.begin(), inSeries.end(), d.path) != inSeries.end()) continue;
            add(d.path);
        }
    }
    for (const VtkArrayInfo& a : contents.arrays) add(a.name);
}

/// The survey made here, in whichever process this is.
FileSurvey surveyHere(const fs::path& file, bool listParts) {
    FileSurvey survey;
    survey.kind = classifyFile(file);
    if (listParts && survey.kind && survey.kind->primaryUse == FileUse::Volume) {
        try {
            listVolumeParts(file, survey);
        } catch (const Error& e) {
            // The kind stays known (the dialog still offers its uses); the parts say why they are missing.
            survey.selector.clear();
            survey.parts.clear();
            survey.partsError = e.what();
        }
    }
    return survey;
}

}  // namespace

namespace detail {

void surveyJob(const fs::path& file, MessageReader& request, ReaderChannel& reply) {
    const bool listParts = request.flag();
    reply.library(reader::libraryFor(file));
    const FileSurvey survey = surveyHere(file, listParts);
    MessageWriter out;
    out.flag(survey.kind != nullptr);
    out.u64(survey.kind ? static_cast<std::uint64_t>(survey.kind->id) : 0);
    out.text(survey.selector);
    out.u64(survey.parts.size());
    for (const std::string& part : survey.parts) out.text(part);
    out.text(survey.partsError);
    reply.result(out);
}

}  // namespace detail

FileSurvey surveyFile(const fs::path& file, bool listParts) {
    if (!readsInReaderProcess()) return surveyHere(file, listParts);
    FileSurvey survey;
    reader::MessageWriter request;
    request.flag(listParts);
    reader::runReaderJob(file, "survey", request, {}, [&](reader::ReplyStream& reply) {
        reader::MessageReader& in = reply.header();
        const bool known = in.flag();
        const std::uint64_t id = in.u64();
        if (known) {
            const auto kinds = fileKinds();
            const auto it = std::find_if(kinds.begin(), kinds.end(), [&](const FileKind& k) { return static_cast<std::uint64_t>(k.id) == id; });
            if (it == kinds.end()) throw reader::MalformedMessage();
            survey.kind = &*it;
        }
        survey.selector = in.text();
        survey.parts.resize(static_cast<std::size_t>(in.count(sizeof(std::uint64_t))));
        for (std::string& part : survey.parts) part = in.text();
        survey.partsError = in.text();
    });
    return survey;
}

const FileKind& surveyedKindOf(const fs::path& file) {
    if (!readsInReaderProcess()) return fileKindOf(file);
    if (const FileKind* kind = surveyFile(file, false).kind) return *kind;
    throw noKindError(file);  // without classifying again here
}

}  // namespace bauvox::importers
