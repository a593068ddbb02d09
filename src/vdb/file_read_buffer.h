#pragma once
/// @file file_read_buffer.h
/// @brief A stream buffer over a file that answers position queries without a system call.

#include <cstdint>
#include <streambuf>
#include <string>
#include <vector>

namespace zeta {

/// @brief std::streambuf reading a file through a large buffer with pread.
/// @details Why not std::filebuf: OpenVDB asks for the stream position (tellg) before every
/// leaf it reads, and std::filebuf answers each query with an lseek and throws its buffer
/// away. Here a position inside the buffer is arithmetic, and a seek there moves the read
/// pointer only. Input only; a read past the end gives end of file.
class FileReadBuffer : public std::streambuf {
public:
    /// Bytes read from the file at a time.
    static constexpr std::size_t kBufferBytes = std::size_t(1) << 20;

    /// @throw std::runtime_error naming @a path if it cannot be opened for reading.
    explicit FileReadBuffer(const std::string& path);
    ~FileReadBuffer() override;
    FileReadBuffer(const FileReadBuffer&) = delete;
    FileReadBuffer& operator=(const FileReadBuffer&) = delete;

protected:
    int_type underflow() override;
    std::streamsize xsgetn(char_type* s, std::streamsize n) override;
    pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override;
    pos_type seekpos(pos_type pos, std::ios_base::openmode which) override;

private:
    /// File offset of the byte gptr() points at.
    std::uint64_t position() const { return mStart + std::uint64_t(gptr() - eback()); }
    /// Up to @a n bytes from file offset @a offset into @a s; fewer only at the end or on an error.
    std::size_t readAt(std::uint64_t offset, char* s, std::size_t n) const;

    int mFd;
    std::uint64_t mSize = 0;   ///< bytes of the file when opened
    std::uint64_t mStart = 0;  ///< file offset of eback()
    std::vector<char> mBuffer;
};

} // namespace zeta
