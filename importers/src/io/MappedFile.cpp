#include "io/MappedFile.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers::io {

namespace fs = std::filesystem;

MappedFile::MappedFile(const fs::path& file) : path_(file) {
    std::error_code ec;
    const auto status = fs::status(file, ec);
    if (ec || !fs::exists(status)) throw FileError(file, "no such file");
    if (fs::is_directory(status)) throw FileError(file, "is a directory, not a file");
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw FileError(file, std::string("cannot open for reading: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        ::close(fd);
        throw FileError(file, "cannot read its size");
    }
    if (st.st_size == 0) {
        ::close(fd);
        throw FileError(file, "file is empty");
    }
    size_ = static_cast<std::size_t>(st.st_size);
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    ::close(fd);
    if (p == MAP_FAILED) throw FileError(file, std::string("cannot map into memory: ") + std::strerror(errno));
    data_ = static_cast<const char*>(p);
}

MappedFile::~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
}

}  // namespace bauvox::importers::io
