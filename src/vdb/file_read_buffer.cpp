#include "vdb/file_read_buffer.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace zeta {

FileReadBuffer::FileReadBuffer(const std::string& path) : mFd(::open(path.c_str(), O_RDONLY | O_CLOEXEC))
{
    if (mFd < 0) throw std::runtime_error(path + ": cannot open it for reading: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(mFd, &st) != 0) {
        const int error = errno;
        ::close(mFd);
        throw std::runtime_error(path + ": cannot read its size: " + std::strerror(error));
    }
    mSize = std::uint64_t(st.st_size);
    mBuffer.resize(kBufferBytes);
    setg(mBuffer.data(), mBuffer.data(), mBuffer.data());
}

FileReadBuffer::~FileReadBuffer()
{
    ::close(mFd);
}

std::size_t
FileReadBuffer::readAt(std::uint64_t offset, char* s, std::size_t n) const
{
    std::size_t done = 0;
    while (done < n) {
        const ssize_t got = ::pread(mFd, s + done, n - done, off_t(offset + done));
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) break;
        done += std::size_t(got);
    }
    return done;
}

FileReadBuffer::int_type
FileReadBuffer::underflow()
{
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    mStart = position();
    const std::size_t n = readAt(mStart, mBuffer.data(), mBuffer.size());
    setg(mBuffer.data(), mBuffer.data(), mBuffer.data() + n);
    return n == 0 ? traits_type::eof() : traits_type::to_int_type(*gptr());
}

std::streamsize
FileReadBuffer::xsgetn(char_type* s, std::streamsize n)
{
    if (n <= 0) return 0;
    // What the buffer holds first, then a rest of a buffer or more straight from the file.
    std::size_t done = std::min(std::size_t(n), std::size_t(egptr() - gptr()));
    std::memcpy(s, gptr(), done);
    gbump(int(done));
    const std::size_t rest = std::size_t(n) - done;
    if (rest >= mBuffer.size()) {
        const std::uint64_t at = position();
        const std::size_t got = readAt(at, s + done, rest);
        mStart = at + got;
        setg(mBuffer.data(), mBuffer.data(), mBuffer.data());
        return std::streamsize(done + got);
    }
    if (rest > 0 && underflow() != traits_type::eof()) {
        const std::size_t more = std::min(rest, std::size_t(egptr() - gptr()));
        std::memcpy(s + done, gptr(), more);
        gbump(int(more));
        done += more;
    }
    return std::streamsize(done);
}

FileReadBuffer::pos_type
FileReadBuffer::seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which)
{
    const off_type base = dir == std::ios_base::beg   ? 0
                          : dir == std::ios_base::cur ? off_type(position())
                                                      : off_type(mSize);
    return seekpos(pos_type(base + off), which);
}

FileReadBuffer::pos_type
FileReadBuffer::seekpos(pos_type pos, std::ios_base::openmode which)
{
    const off_type to = off_type(pos);
    if (!(which & std::ios_base::in) || to < 0) return pos_type(off_type(-1));
    const std::uint64_t target = std::uint64_t(to);
    // Inside the buffer (where a position query lands): move the read pointer only.
    if (target >= mStart && target <= mStart + std::uint64_t(egptr() - eback())) {
        setg(eback(), eback() + (target - mStart), egptr());
    } else {
        mStart = target;
        setg(mBuffer.data(), mBuffer.data(), mBuffer.data());
    }
    return pos;
}

} // namespace zeta
