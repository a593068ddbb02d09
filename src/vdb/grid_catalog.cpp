#include "vdb/grid_catalog.h"

#include "core/error.h"

#include <openvdb/io/Stream.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>
#include <sstream>

namespace zeta {

void
initializeOpenVdb()
{
    static const bool once = [] {
        openvdb::initialize();
        return true;
    }();
    (void)once;
}

namespace {

std::atomic<bool> gSandboxedReads{false};

/// Every grid of @a path, read whole.
openvdb::GridPtrVec
readGrids(const std::string& path)
{
    // Why a stream that throws, not io::File: io::File ignores short reads, so a
    // truncated file gave garbage counts (endless loops, huge allocations) or grids
    // silently missing their voxels. This stream stops at the first missing byte.
    std::ifstream in(path, std::ios::binary);
    in.exceptions(std::ios::failbit | std::ios::badbit);
    openvdb::io::Stream stream(in, /*delayLoad=*/false);
    return *stream.getGrids();
}

/// The sandboxed child's exit status when the reader threw (the in-process read reports it);
/// 0 is a clean read. Why not 1: a sanitizer's report exits with 1, and that is a crash.
constexpr int kChildReadThrew = 86;

/// @brief Read @a path in a child process first; throw if the reader crashes there.
/// @details Why: OpenVDB 10's bloscFromStream reads a chunk of the size the file claims
/// before checking it against the buffer, so a damaged size field overruns the heap; the
/// child takes that crash (a signal, or a sanitizer's report and exit) and the parent
/// refuses the file.
void
probeInChild(const std::string& path)
{
    const pid_t pid = ::fork();
    if (pid < 0) return;  // no child to spare: read in-process as without the sandbox
    if (pid == 0) {
        // The crash's report (glibc writes to the terminal unless told otherwise) is not
        // the user's concern: the parent says what happened in one line.
        ::setenv("LIBC_FATAL_STDERR_", "1", 1);
        const int null = ::open("/dev/null", O_WRONLY);
        if (null >= 0) ::dup2(null, STDERR_FILENO);
        int code = 0;
        try {
            readGrids(path);
        } catch (...) {
            code = kChildReadThrew;
        }
        ::_exit(code);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFSIGNALED(status)) {
        throw InputError(path + ": not a readable VDB file (damaged: OpenVDB's reader crashed on it, signal " +
                         std::to_string(WTERMSIG(status)) + ")");
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != kChildReadThrew) {
        throw InputError(path + ": not a readable VDB file (damaged: OpenVDB's reader failed on it, exit status " +
                         std::to_string(WEXITSTATUS(status)) + ")");
    }
}

std::string
describeEntries(const std::vector<CatalogEntry>& entries)
{
    std::ostringstream os;
    const char* sep = "";
    for (const auto& e : entries) {
        os << sep << "'" << e.selector << "' (" << e.type << ")";
        sep = ", ";
    }
    return entries.empty() ? std::string("none") : os.str();
}

} // namespace

void
setSandboxedReads(bool on)
{
    gSandboxedReads.store(on);
}

GridCatalog::GridCatalog(const std::string& path) : mPath(path)
{
    initializeOpenVdb();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a .vdb file");

    if (gSandboxedReads.load()) probeInChild(path);
    try {
        mGrids = readGrids(path);
        std::map<std::string, int> seen;
        for (const auto& g : mGrids) {
            CatalogEntry e;
            e.name = g->getName();
            e.duplicate = seen[e.name]++;
            e.selector = e.duplicate == 0 ? e.name : e.name + "[" + std::to_string(e.duplicate) + "]";
            e.type = g->valueType();
            e.scalar = g->isType<openvdb::FloatGrid>() || g->isType<openvdb::DoubleGrid>();
            mEntries.push_back(std::move(e));
        }
    } catch (const InputError&) {
        throw;
    } catch (const std::ios_base::failure&) {
        throw InputError(path + ": not a readable VDB file (it ends before its data does: truncated or damaged)");
    } catch (const std::bad_alloc&) {
        throw InputError(path + ": not a readable VDB file (damaged: a block claims more memory than there is)");
    } catch (const std::exception& e) {
        throw InputError(path + ": not a readable VDB file (" + e.what() + ")");
    }
    // A grid named NAME[K] by its author would shadow our duplicate selectors.
    for (auto& e : mEntries) {
        if (e.duplicate > 0 || e.name.find('[') == std::string::npos) continue;
        e.selector = e.name + "[0]";
    }
}

const CatalogEntry&
GridCatalog::select(const std::string& selector) const
{
    if (selector.empty()) {
        for (const auto& e : mEntries) {
            if (e.name == "density" && e.scalar) return e;
        }
        for (const auto& e : mEntries) {
            if (e.scalar) return e;
        }
        throw InputError(mPath + ": no scalar float or double grid to render (grids: " +
                         describeEntries(mEntries) + ")");
    }
    const CatalogEntry& e = find(selector);
    if (!e.scalar) {
        throw InputError(mPath + ": grid '" + selector + "' is a " + e.type +
                         " grid; zeta renders scalar float or double grids as density");
    }
    return e;
}

const CatalogEntry&
GridCatalog::find(const std::string& selector) const
{
    for (const auto& e : mEntries) {
        if (e.selector == selector || (e.duplicate == 0 && e.name + "[0]" == selector)) return e;
    }
    throw InputError(mPath + ": no grid '" + selector + "' (grids: " + describeEntries(mEntries) + ")");
}

openvdb::GridBase::Ptr
GridCatalog::read(const CatalogEntry& entry) const
{
    for (std::size_t i = 0; i < mEntries.size(); ++i) {
        if (mEntries[i].name == entry.name && mEntries[i].duplicate == entry.duplicate) return mGrids[i];
    }
    throw InputError(mPath + ": no grid '" + entry.selector + "'");
}

} // namespace zeta
