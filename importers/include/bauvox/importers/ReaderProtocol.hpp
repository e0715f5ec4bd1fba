#pragma once

// What goes between bauvox and its reader process (docs/design.md, "The reader process"): one
// request on the child's standard input, then frames on its standard output, each a tag byte, a
// 64-bit length and that many bytes. A result frame may be followed by bulk bytes (a volume's
// voxels) whose length its header gives; the parent reads those straight into their final buffer.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/UnstructuredMesh.hpp"

namespace bauvox::importers::reader {

/// A message from the other process that does not parse (its memory may be damaged).
class MalformedMessage : public Error {
public:
    MalformedMessage() : Error("the reader process sent a malformed message") {}
};

/// A message being built: fixed-width little-endian numbers (both ends are this machine) and
/// length-prefixed strings.
class MessageWriter {
public:
    void u8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
    void u64(std::uint64_t v) { raw(&v, sizeof v); }
    void f64(double v) { raw(&v, sizeof v); }
    void flag(bool v) { u8(v ? 1 : 0); }
    void text(std::string_view s) {
        u64(s.size());
        raw(s.data(), s.size());
    }
    void vec3(const glm::dvec3& v) { raw(&v, sizeof v); }
    void mat3(const glm::dmat3& m) { raw(&m, sizeof m); }
    void mat4(const glm::dmat4& m) { raw(&m, sizeof m); }
    void optionalF64(const std::optional<double>& v) {
        flag(v.has_value());
        if (v) f64(*v);
    }
    void raw(const void* data, std::size_t n) { bytes_.append(static_cast<const char*>(data), n); }

    const std::string& bytes() const noexcept { return bytes_; }

private:
    std::string bytes_;
};

/// Reads what MessageWriter wrote; every read is bounds-checked (the other end may be a process
/// whose memory a corrupt file damaged). @throws MalformedMessage.
class MessageReader {
public:
    explicit MessageReader(std::string_view data) : data_(data) {}
    std::uint8_t u8();
    std::uint64_t u64();
    double f64();
    bool flag();
    std::string text();
    glm::dvec3 vec3();
    glm::dmat3 mat3();
    glm::dmat4 mat4();
    std::optional<double> optionalF64();
    /// A count of items of at least @p itemBytes each that the rest of the message can hold.
    std::uint64_t count(std::size_t itemBytes);
    void raw(void* out, std::size_t n);
    bool atEnd() const noexcept { return at_ == data_.size(); }

private:
    std::string_view data_;
    std::size_t at_ = 0;
};

/// What every grid carries besides its voxels and shape, written and read in one place for Volume
/// and BrickedVolume: name, unit, spacing, origin, direction, localToBuilding. Reading applies the
/// setters' checks (@throws Error for a spacing or transform they refuse).
void writeGridPlacement(MessageWriter& out, const Volume& volume);
void writeGridPlacement(MessageWriter& out, const BrickedVolume& bricks);
void readGridPlacement(MessageReader& in, Volume& volume);
void readGridPlacement(MessageReader& in, BrickedVolume& bricks);

/// Every piece of a Volume except its voxels, written in one place: dims, scalar type, step
/// count, times, then writeGridPlacement's fields.
void writeVolumeHeader(MessageWriter& out, const Volume& volume);
/// A zero-filled Volume with the header's metadata, its voxels to be filled by the caller.
/// @throws Error for a malformed header, LimitError when the volume exceeds this process's cap.
std::shared_ptr<Volume> readVolumeHeader(MessageReader& in);

/// The child's end of the reply: frames to standard output.
class ReaderChannel;
/// The parent's view of a result.
class ReplyStream;

/// An unstructured mesh (VTK's and OpenFOAM's readers) as a result: a header with everything but
/// the arrays (times, skipped cells, each field's name, location, components and steps, each
/// array's length), written in this one place, then each array as bulk bytes: points, shapes,
/// the cell and face offsets and ids, then every field's steps.
void sendUnstructuredMesh(ReaderChannel& reply, const UnstructuredMesh& mesh);
/// The other end of sendUnstructuredMesh: the arrays go from the pipe straight into the new mesh.
/// @throws MalformedMessage (a bad header or cell shape), LimitError when the arrays exceed this
/// process's memory cap; the caller validates the mesh's ids (UnstructuredMesh::validate).
UnstructuredMesh receiveUnstructuredMesh(ReplyStream& reply);


class ReaderChannel {
public:
    explicit ReaderChannel(int fd) : fd_(fd) {}
    /// Progress of the read (rate-limited here; the parent's callback decides about cancelling).
    void progress(double fraction, std::string_view stage);
    ProgressCallback progressCallback();
    /// Which library is about to parse the file ("the HDF5 library"): the name a crash is blamed on.
    void library(std::string_view name);
    /// The result's header; bulk bytes may follow.
    void result(const MessageWriter& header);
    void bulk(std::span<const std::byte> bytes);
    /// An error frame: kind (ReaderErrorKind), file, message.
    void error(std::uint8_t kind, const std::filesystem::path& file, std::string_view message);
    void frame(char tag, std::string_view payload);

private:
    void write(const void* data, std::size_t n);
    int fd_;
    double lastFraction_ = -1.0;
    std::string lastStage_;
};

/// The parent's view of a result: its header, then the bulk bytes that follow it.
class ReplyStream {
public:
    virtual ~ReplyStream() = default;
    virtual MessageReader& header() = 0;
    /// Fills @p out from the pipe (progress and cancelling keep working meanwhile).
    virtual void bulk(std::span<std::byte> out) = 0;
};

/// The library that parses @p file, as a crash names it ("the HDF5 library", "bauvox's NRRD
/// reader"): classifies the file (run it in the reader process: recognising may open the file).
std::string libraryFor(const std::filesystem::path& file);

/// Inside the reader process: names the library about to parse, which a crash from now on is
/// blamed on (bauvox's legacy VTK reader handing an unstructured grid on to VTK's). Elsewhere it
/// does nothing.
void announceLibrary(std::string_view name);

/// A job the reader process runs: reads @p file as @p request says and answers on @p reply.
using ReaderJob = void (*)(const std::filesystem::path& file, MessageReader& request, ReaderChannel& reply);

/// Makes @p job available to the reader process under @p name (the importers' own jobs are
/// built in; the app adds `info`). Call before runReaderProcess, e.g. from a static initializer.
void registerReaderJob(std::string_view name, ReaderJob job);

/// Runs @p job on @p file in a reader process and hands its result to @p receive. Errors the
/// child reports are rethrown as their own type (FileError, LimitError); a crash, a signal, an
/// exceeded limit or the timeout become a FileError naming @p file; a false from @p progress
/// kills the child and throws Cancelled.
void runReaderJob(const std::filesystem::path& file, std::string_view job, const MessageWriter& request,
                  const ProgressCallback& progress, const std::function<void(ReplyStream&)>& receive);

}  // namespace bauvox::importers::reader
