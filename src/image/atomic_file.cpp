#include "zeta/files.h"

#include "zeta/error.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace zeta {

namespace fs = std::filesystem;

namespace {

fs::path
folderOf(const std::string& path)
{
    const fs::path parent = fs::path(path).parent_path();
    return parent.empty() ? fs::path(".") : parent;
}

/// Flush a written file's data to disk before it is renamed into place.
void
syncFile(const std::string& path)
{
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw InputError(path + ": cannot reopen to flush: " + std::strerror(errno));
    const int rc = ::fsync(fd);
    ::close(fd);
    if (rc != 0) throw InputError(path + ": cannot flush to disk: " + std::strerror(errno));
}

} // namespace

void
checkWritable(const std::string& path)
{
    if (path.empty()) throw InputError("output path is empty");
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw InputError(path + ": is a folder, not an output file");
    const fs::path folder = folderOf(path);
    if (!fs::is_directory(folder, ec)) throw InputError(path + ": folder " + folder.string() + " does not exist");
    if (::access(folder.c_str(), W_OK) != 0) throw InputError(path + ": folder " + folder.string() + " is not writable");
    if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0) throw InputError(path + ": file is not writable");
    // Why a probe file: permissions are not the whole story (a read-only mount, /proc, a full
    // quota); the temporary file writeAtomically() makes there must be creatable.
    const fs::path probe = folder / (".zeta-probe-" + std::to_string(::getpid()));
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0 && errno != EEXIST) {
        throw InputError(path + ": cannot create a file in folder " + folder.string() + ": " + std::strerror(errno));
    }
    if (fd >= 0) {
        ::close(fd);
        ::unlink(probe.c_str());
    }
}

namespace {

/// Longest temporary path a signal handler can be told about.
constexpr std::size_t kMaxTempPath = 4096;
char gTempPath[kMaxTempPath];
std::atomic<bool> gWriting{false};

/// Publishes @a tmp as the file being written while it lives.
class TempInProgress {
public:
    explicit TempInProgress(const std::string& tmp)
    {
        if (tmp.size() >= kMaxTempPath) return;
        std::memcpy(gTempPath, tmp.c_str(), tmp.size() + 1);
        gWriting.store(true);
        mPublished = true;
    }
    ~TempInProgress()
    {
        if (mPublished) gWriting.store(false);
    }

private:
    bool mPublished = false;
};

} // namespace

const char*
temporaryFileInProgress()
{
    return gWriting.load() ? gTempPath : nullptr;
}

void
writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write)
{
    static std::atomic<unsigned> counter{0};
    const fs::path target(path);
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + std::string.
    std::string name(".");
    name += target.filename().string();
    name += ".zeta-tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    const fs::path tmp = folderOf(path) / name;
    const TempInProgress published(tmp.string());
    try {
        write(tmp.string());
        syncFile(tmp.string());
        fs::rename(tmp, target);
    } catch (const InputError& e) {
        // The user named the output, not its temporary file: say the output's name.
        std::error_code ec;
        fs::remove(tmp, ec);
        std::string why = e.what();
        for (std::size_t at = why.find(tmp.string()); at != std::string::npos; at = why.find(tmp.string(), at)) {
            why.replace(at, tmp.string().size(), path);
            at += path.size();
        }
        throw InputError(why);
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
}

} // namespace zeta
