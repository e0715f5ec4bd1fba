#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace bauvox {

/// Base of every expected failure in bauvox (bad file, bad scene, refused allocation, no GL).
/// The message is complete and user-facing; the command line prints it after "bauvox: error: ".
/// Programmer errors are assertions, never an Error.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A file could not be read or written, or its contents are wrong. The message starts with the
/// file's path: "room.vdb: grid \"temperature\" not found".
class FileError : public Error {
public:
    /// @param file the file at fault; @param reason what is wrong with it, without the path.
    FileError(const std::filesystem::path& file, const std::string& reason);

    /// The file at fault.
    const std::filesystem::path& file() const noexcept { return file_; }
    /// What is wrong with the file, without its path.
    const std::string& reason() const noexcept { return reason_; }

private:
    std::filesystem::path file_;
    std::string reason_;
};

/// A scene description is malformed. The message starts with the JSON path of the offending
/// value: "volumes[1].mode: unknown mode \"boundry\"".
class SceneError : public Error {
public:
    /// @param jsonPath where in the document ("camera.position[2]"); @param reason what is wrong.
    SceneError(const std::string& jsonPath, const std::string& reason);

    const std::string& jsonPath() const noexcept { return jsonPath_; }
    const std::string& reason() const noexcept { return reason_; }

private:
    std::string jsonPath_;
    std::string reason_;
};

/// A size computation overflowed, or an allocation would exceed the configured memory cap.
/// Thrown before anything is allocated.
class LimitError : public Error {
public:
    using Error::Error;
};

}  // namespace bauvox
