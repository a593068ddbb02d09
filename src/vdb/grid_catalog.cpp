#include "vdb/grid_catalog.h"

#include "vdb/file_read_buffer.h"
#include "vdb/grid_handover.h"
#include "vdb/sandboxed_read.h"
#include "zeta/error.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include <openvdb/io/Stream.h>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>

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

/// The CLI's reader process, while sandboxed reads are on.
std::mutex gSandboxMutex;
std::shared_ptr<SandboxedReader> gSandbox;

std::shared_ptr<SandboxedReader>
sandbox()
{
    std::lock_guard<std::mutex> lock(gSandboxMutex);
    return gSandbox;
}

/// Every grid of @a path, read whole.
openvdb::GridPtrVec
readGrids(const std::string& path)
{
    // Why a stream that throws, not io::File: io::File ignores short reads, so a
    // truncated file gave garbage counts (endless loops, huge allocations) or grids
    // silently missing their voxels. This stream stops at the first missing byte.
    FileReadBuffer file(path);
    std::istream in(&file);
    in.exceptions(std::ios::failbit | std::ios::badbit);
    openvdb::io::Stream stream(in, /*delayLoad=*/false);
    return *stream.getGrids();
}

/// @brief Every grid of @a path, read whole.
/// @throw InputError naming @a path and what is wrong with it.
openvdb::GridPtrVec
readGridsOrRefuse(const std::string& path)
{
    try {
        return readGrids(path);
    } catch (const std::ios_base::failure&) {
        throw InputError(path + ": not a readable VDB file (it ends before its data does: truncated or damaged)");
    } catch (const std::bad_alloc&) {
        throw InputError(path + ": not a readable VDB file (damaged: a block claims more memory than there is)");
    } catch (const std::exception& e) {
        throw InputError(path + ": not a readable VDB file (" + e.what() + ")");
    }
}

/// @brief Refuses a path that is not there or is a folder, before any child reads it.
void
checkIsAFile(const std::string& path)
{
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a .vdb file");
}

/// Write all of @a text to the memory file @a fd, from offset 0.
void
writeText(int fd, const std::string& text)
{
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::pwrite(fd, text.data() + done, text.size() - done, off_t(done));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw std::runtime_error("the description does not fit the memory file");
        done += std::size_t(n);
    }
}

/// The whole of the memory file @a fd as text.
std::string
readText(int fd)
{
    struct stat st {};
    if (::fstat(fd, &st) != 0) return "";
    std::string text(std::size_t(st.st_size), '\0');
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::pread(fd, text.data() + done, text.size() - done, off_t(done));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return "";
        done += std::size_t(n);
    }
    return text;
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
    // OpenVDB is initialized before the fork, so each child starts with its types registered.
    initializeOpenVdb();
    std::shared_ptr<SandboxedReader> reader;
    if (on) {
        reader = std::make_shared<SandboxedReader>([](const std::string& path, ReadPurpose purpose,
                                                      int handOver) -> std::string {
            // Why never freed: the child exits right after; taking the trees apart would
            // only delay the answer (a tenth of a second on a 400 MB grid).
            auto* grids = new openvdb::GridPtrVec;
            try {
                *grids = readGridsOrRefuse(path);
            } catch (const InputError& e) {
                return e.what();
            }
            if (handOver < 0) return "";
            try {
                if (purpose == ReadPurpose::Description) writeText(handOver, describeCatalog(GridCatalog(path, *grids)));
                else writeHandOver(*grids, handOver);
            } catch (const std::exception&) {
                // Not the file's fault (no memory for the copy): an empty hand-over, and
                // the caller reads the file itself.
                (void)::ftruncate(handOver, 0);
            }
            return "";
        });
    }
    std::lock_guard<std::mutex> lock(gSandboxMutex);
    gSandbox = std::move(reader);
}

std::optional<std::string>
describeInSandbox(const std::string& path)
{
    checkIsAFile(path);
    const auto reader = sandbox();
    if (!reader) return std::nullopt;
    OwnedFd handOver;
    const std::string refused = reader->read(path, &handOver, ReadPurpose::Description);
    if (!refused.empty()) throw InputError(refused);
    std::string text = handOver ? readText(handOver.get()) : "";
    if (text.empty()) return std::nullopt;
    return text;
}

GridCatalog::GridCatalog(const std::string& path, openvdb::GridPtrVec grids) : mPath(path), mGrids(std::move(grids))
{
    listEntries();
}

GridCatalog::GridCatalog(const std::string& path) : mPath(path)
{
    initializeOpenVdb();
    checkIsAFile(path);

    bool handed = false;
    if (const auto reader = sandbox()) {
        // The child's verdict stands: a file it could not read is not read again here. A
        // file it read comes back in its hand-over, so it is parsed once.
        OwnedFd handOver;
        const std::string refused = reader->read(path, &handOver);
        if (!refused.empty()) throw InputError(refused);
        struct stat st {};
        if (handOver && ::fstat(handOver.get(), &st) == 0 && st.st_size > 0) {
            mGrids = readHandOver(handOver.get());
            handed = true;
        }
    }
    if (!handed) mGrids = readGridsOrRefuse(path);
    listEntries();
}

void
GridCatalog::listEntries()
{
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
