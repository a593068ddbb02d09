/// @file grid_handover.cpp
/// @brief zeta/vdb/grid_handover.h: the reader child's grids, copied into zeta node by node.
///
/// Layout (native byte order and sizes; written and read by the same build):
///   "zetaHO01", u64 grid count, then per grid: u64 kind, u64 shell bytes, the shell (an
///   OpenVDB stream of one grid: the whole grid for kind Stream, else the grid with an empty
///   tree: metadata, transform, background). A tree of kind Float..Vec3D follows as
///   u64 counts of root tiles, upper nodes, lower nodes and leaves, then fixed-size records:
///   root tile (coord, value, active), upper (origin, child mask, value mask, every table
///   value), lower (upper number, origin, masks, table, first leaf, leaf count), leaf (origin,
///   value mask, values). Records of one kind are contiguous, so a reader finds the n-th at a
///   known offset and threads read different nodes at once.

#include "vdb/grid_handover.h"

#include "core/parallel_for.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openvdb/io/Stream.h>
#include <tbb/blocked_range.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace zeta {

namespace {

constexpr char kMagic[8] = {'z', 'e', 't', 'a', 'H', 'O', '0', '1'};

/// How a grid is handed over: its whole OpenVDB stream, or its nodes for these value types.
enum class Kind : std::uint64_t { Stream = 0, Float = 1, Double = 2, Vec3S = 3, Vec3D = 4 };

/// Buffered writes to a file descriptor, from offset 0.
class Writer {
public:
    explicit Writer(int fd) : mFd(fd) { mBuffer.reserve(kBufferBytes); }

    void bytes(const void* data, std::size_t size)
    {
        if (mBuffer.size() + size > kBufferBytes) flush();
        if (size >= kBufferBytes) {
            writeAt(static_cast<const char*>(data), size);
            return;
        }
        const char* p = static_cast<const char*>(data);
        mBuffer.insert(mBuffer.end(), p, p + size);
    }
    template <typename T>
    void value(const T& v)
    {
        bytes(&v, sizeof(T));
    }
    template <typename MaskT>
    void mask(const MaskT& m)
    {
        for (openvdb::Index w = 0; w < MaskT::WORD_COUNT; ++w) value(m.template getWord<typename MaskT::Word>(w));
    }
    void flush()
    {
        writeAt(mBuffer.data(), mBuffer.size());
        mBuffer.clear();
    }
private:
    void writeAt(const char* p, std::size_t size)
    {
        while (size > 0) {
            const ssize_t n = ::write(mFd, p, size);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) throw std::runtime_error(std::string("grid hand-over: write failed: ") + std::strerror(errno));
            p += n;
            size -= std::size_t(n);
        }
    }

    static constexpr std::size_t kBufferBytes = std::size_t(4) << 20;

    int mFd;
    std::vector<char> mBuffer;
};

/// The hand-over file mapped read-only; threads read records at known offsets at once.
/// Why a mapping rather than pread: the leaves are copied from the file's pages straight into
/// their buffers, with no staging copy (measured on smoke1: see readTree).
class Reader {
public:
    explicit Reader(int fd) : mFd(fd)
    {
        struct stat st {};
        if (::fstat(fd, &st) != 0) throw std::runtime_error("grid hand-over: cannot stat the memory file");
        mSize = std::uint64_t(st.st_size);
        if (mSize == 0) return;
        void* p = ::mmap(nullptr, mSize, PROT_READ, MAP_SHARED, fd, 0);
        if (p == MAP_FAILED) throw std::runtime_error(std::string("grid hand-over: cannot map the memory file: ") + std::strerror(errno));
        mBytes = static_cast<const char*>(p);
    }
    ~Reader()
    {
        if (mBytes) ::munmap(const_cast<char*>(mBytes), mSize);
    }
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;

    std::uint64_t size() const { return mSize; }

    /// The @a size bytes at @a offset, which must lie inside the file.
    const char* at(std::uint64_t offset, std::uint64_t size) const
    {
        if (offset > mSize || size > mSize - offset) throw std::runtime_error("grid hand-over: truncated");
        return mBytes + offset;
    }
    void read(std::uint64_t offset, void* data, std::size_t size) const { std::memcpy(data, at(offset, size), size); }

    /// Give the memory of bytes already copied in back to the system.
    void release(std::uint64_t offset, std::uint64_t size) const
    {
        // Why it may fail quietly: it only lowers the peak memory, the data stays right.
        (void)::fallocate(mFd, FALLOC_FL_PUNCH_HOLE | FALLOC_FL_KEEP_SIZE, off_t(offset), off_t(size));
    }

private:
    int mFd;
    std::uint64_t mSize = 0;
    const char* mBytes = nullptr;
};

/// Reads fields in order from a record already in memory.
class Fields {
public:
    explicit Fields(const char* p) : mP(p) {}
    template <typename T>
    T value()
    {
        T v;
        std::memcpy(&v, mP, sizeof(T));
        mP += sizeof(T);
        return v;
    }
    template <typename MaskT>
    MaskT mask()
    {
        MaskT m;
        for (openvdb::Index w = 0; w < MaskT::WORD_COUNT; ++w) m.template getWord<typename MaskT::Word>(w) = value<typename MaskT::Word>();
        return m;
    }
    const char* here() const { return mP; }
    void skip(std::size_t n) { mP += n; }

private:
    const char* mP;
};

/// One grid as OpenVDB's stream, without the statistics metadata the writer would add.
std::string
streamOf(const openvdb::GridBase::ConstPtr& grid)
{
    std::ostringstream os(std::ios::binary);
    openvdb::io::Stream stream(os);
    stream.setGridStatsMetadataEnabled(false);
    stream.write(openvdb::GridCPtrVec{grid});
    return os.str();
}

openvdb::GridBase::Ptr
gridOfStream(const std::string& bytes)
{
    std::istringstream is(bytes, std::ios::binary);
    openvdb::io::Stream stream(is, /*delayLoad=*/false);
    const auto grids = stream.getGrids();
    if (!grids || grids->size() != 1) throw std::runtime_error("grid hand-over: a shell without its grid");
    return (*grids)[0];
}

/// The node types of a standard tree of value type T.
template <typename GridT>
struct Nodes {
    using Tree = typename GridT::TreeType;
    using Root = typename Tree::RootNodeType;
    using Upper = typename Root::ChildNodeType;
    using Lower = typename Upper::ChildNodeType;
    using Leaf = typename Lower::ChildNodeType;
    using Value = typename GridT::ValueType;

    static constexpr std::size_t kCoord = 3 * sizeof(std::int32_t);
    static constexpr std::size_t kRootTile = kCoord + sizeof(Value) + 1;
    static constexpr std::size_t kUpper =
        kCoord + 2 * Upper::NodeMaskType::WORD_COUNT * sizeof(typename Upper::NodeMaskType::Word) +
        Upper::NUM_VALUES * sizeof(Value);
    static constexpr std::size_t kLower = sizeof(std::uint64_t) + kCoord +
                                          2 * Lower::NodeMaskType::WORD_COUNT * sizeof(typename Lower::NodeMaskType::Word) +
                                          Lower::NUM_VALUES * sizeof(Value) + 2 * sizeof(std::uint64_t);
    static constexpr std::size_t kLeaf =
        kCoord + Leaf::NodeMaskType::WORD_COUNT * sizeof(typename Leaf::NodeMaskType::Word) + Leaf::SIZE * sizeof(Value);
};

void
writeCoord(Writer& w, const openvdb::Coord& c)
{
    for (int a = 0; a < 3; ++a) w.value(std::int32_t(c[a]));
}

openvdb::Coord
coordOf(Fields& f)
{
    const std::int32_t x = f.value<std::int32_t>(), y = f.value<std::int32_t>(), z = f.value<std::int32_t>();
    return openvdb::Coord(x, y, z);
}

/// An internal node's masks and every table value (children's slots hold the zero value).
template <typename NodeT>
void
writeTable(Writer& w, const NodeT& node)
{
    using Value = typename NodeT::ValueType;
    w.mask(node.getChildMask());
    w.mask(node.getValueMask());
    std::vector<Value> table(NodeT::NUM_VALUES, openvdb::zeroVal<Value>());
    for (auto it = node.cbeginValueAll(); it; ++it) table[it.pos()] = *it;
    w.bytes(table.data(), table.size() * sizeof(Value));
}

/// The tiles of a table written by writeTable, into @a node (made empty, with the background).
template <typename NodeT>
void
readTable(Fields& f, NodeT& node, const typename NodeT::ValueType& background)
{
    using Value = typename NodeT::ValueType;
    using Mask = typename NodeT::NodeMaskType;
    const Mask child = f.template mask<Mask>(), on = f.template mask<Mask>();
    for (openvdb::Index n = 0; n < NodeT::NUM_VALUES; ++n) {
        Value v;
        std::memcpy(&v, f.here() + n * sizeof(Value), sizeof(Value));
        // A fresh node holds the background, inactive, everywhere; only the rest is set.
        if (!child.isOn(n) && (on.isOn(n) || v != background)) node.addTile(n, v, on.isOn(n));
    }
    f.skip(NodeT::NUM_VALUES * sizeof(Value));
}

template <typename GridT>
void
writeTree(Writer& w, const GridT& grid)
{
    using N = Nodes<GridT>;
    const typename N::Root& root = grid.tree().root();
    std::vector<const typename N::Upper*> uppers;
    std::vector<std::pair<std::uint64_t, const typename N::Lower*>> lowers;
    std::vector<const typename N::Leaf*> leaves;
    std::uint64_t rootTiles = 0;
    for (auto it = root.cbeginValueAll(); it; ++it) ++rootTiles;
    for (auto u = root.cbeginChildOn(); u; ++u) {
        for (auto l = u->cbeginChildOn(); l; ++l) lowers.emplace_back(uppers.size(), &*l);
        uppers.push_back(&*u);
    }
    w.value(rootTiles);
    w.value(std::uint64_t(uppers.size()));
    w.value(std::uint64_t(lowers.size()));
    w.value(std::uint64_t(grid.tree().leafCount()));
    for (auto it = root.cbeginValueAll(); it; ++it) {
        writeCoord(w, it.getCoord());
        w.value(*it);
        w.value(std::uint8_t(it.isValueOn()));
    }
    for (const auto* u : uppers) {
        writeCoord(w, u->origin());
        writeTable(w, *u);
    }
    std::uint64_t firstLeaf = 0;
    for (const auto& [upper, lower] : lowers) {
        w.value(upper);
        writeCoord(w, lower->origin());
        writeTable(w, *lower);
        const std::uint64_t count = lower->getChildMask().countOn();
        w.value(firstLeaf);
        w.value(count);
        firstLeaf += count;
    }
    // Why one thread: writes to one memory file take its lock, and in parallel they were slower.
    for (const auto& [upper, lower] : lowers) {
        for (auto leaf = lower->cbeginChildOn(); leaf; ++leaf) {
            writeCoord(w, leaf->origin());
            w.mask(leaf->getValueMask());
            w.bytes(leaf->buffer().data(), N::Leaf::SIZE * sizeof(typename N::Value));
        }
    }
}

/// The tree writeTree wrote at @a offset, into @a grid's empty tree; returns the offset past it.
template <typename GridT>
std::uint64_t
readTree(const Reader& r, std::uint64_t offset, GridT& grid)
{
    using N = Nodes<GridT>;
    using Value = typename N::Value;
    std::uint64_t counts[4];
    r.read(offset, counts, sizeof(counts));
    offset += sizeof(counts);
    const std::uint64_t rootTiles = counts[0], upperCount = counts[1], lowerCount = counts[2], leafCount = counts[3];
    const std::uint64_t rest = r.size() - offset;
    if (rootTiles > rest / N::kRootTile || upperCount > rest / N::kUpper || lowerCount > rest / N::kLower ||
        leafCount > rest / N::kLeaf) {
        throw std::runtime_error("grid hand-over: counts larger than the file");
    }
    const std::uint64_t tilesAt = offset, uppersAt = tilesAt + rootTiles * N::kRootTile,
                        lowersAt = uppersAt + upperCount * N::kUpper, leavesAt = lowersAt + lowerCount * N::kLower,
                        end = leavesAt + leafCount * N::kLeaf;
    if (end > r.size()) throw std::runtime_error("grid hand-over: truncated");
    const Value background = grid.background();

    std::vector<std::unique_ptr<typename N::Upper>> uppers(upperCount);
    std::vector<std::unique_ptr<typename N::Lower>> lowers(lowerCount);
    std::vector<std::uint64_t> parent(lowerCount);
    parallelFor(tbb::blocked_range<std::uint64_t>(0, upperCount), [&](const tbb::blocked_range<std::uint64_t>& range) {
        for (std::uint64_t i = range.begin(); i < range.end(); ++i) {
            Fields f(r.at(uppersAt + i * N::kUpper, N::kUpper));
            uppers[i] = std::make_unique<typename N::Upper>(coordOf(f), background);
            readTable(f, *uppers[i], background);
        }
    });
    // Each lower node with its leaves, which follow one another in the file.
    parallelFor(tbb::blocked_range<std::uint64_t>(0, lowerCount), [&](const tbb::blocked_range<std::uint64_t>& range) {
        for (std::uint64_t i = range.begin(); i < range.end(); ++i) {
            Fields f(r.at(lowersAt + i * N::kLower, N::kLower));
            parent[i] = f.template value<std::uint64_t>();
            if (parent[i] >= upperCount) throw std::runtime_error("grid hand-over: a lower node without its parent");
            auto lower = std::make_unique<typename N::Lower>(coordOf(f), background);
            readTable(f, *lower, background);
            const std::uint64_t first = f.template value<std::uint64_t>(), count = f.template value<std::uint64_t>();
            if (first > leafCount || count > leafCount - first) throw std::runtime_error("grid hand-over: leaves out of range");
            const char* leafRecords = r.at(leavesAt + first * N::kLeaf, count * N::kLeaf);
            for (std::uint64_t k = 0; k < count; ++k) {
                Fields lf(leafRecords + k * N::kLeaf);
                // Why PartialCreate: the buffer is allocated unfilled (data() allocates it),
                // since every value is copied over it; a filled one cost a memset a leaf.
                auto* leaf = new typename N::Leaf(openvdb::PartialCreate(), coordOf(lf), background);
                leaf->setValueMask(lf.template mask<typename N::Leaf::NodeMaskType>());
                std::memcpy(static_cast<void*>(leaf->buffer().data()), lf.here(), N::Leaf::SIZE * sizeof(Value));
                lower->addLeaf(leaf);
            }
            r.release(leavesAt + first * N::kLeaf, count * N::kLeaf);
            lowers[i] = std::move(lower);
        }
    });

    typename N::Root& root = grid.tree().root();
    for (std::uint64_t i = 0; i < lowerCount; ++i) uppers[parent[i]]->addChild(lowers[i].release());
    for (auto& u : uppers) root.addChild(u.release());
    for (std::uint64_t i = 0; i < rootTiles; ++i) {
        Fields f(r.at(tilesAt + i * N::kRootTile, N::kRootTile));
        const openvdb::Coord c = coordOf(f);
        const Value v = f.template value<Value>();
        root.addTile(c, v, f.template value<std::uint8_t>() != 0);
    }
    return end;
}

Kind
kindOf(const openvdb::GridBase& grid)
{
    if (grid.isType<openvdb::FloatGrid>()) return Kind::Float;
    if (grid.isType<openvdb::DoubleGrid>()) return Kind::Double;
    if (grid.isType<openvdb::Vec3SGrid>()) return Kind::Vec3S;
    if (grid.isType<openvdb::Vec3DGrid>()) return Kind::Vec3D;
    return Kind::Stream;
}

/// Call @a f with the grid @a base as its concrete type, for the kinds written node by node.
template <typename BaseT, typename F>
void
withType(Kind kind, BaseT& base, F&& f)
{
    switch (kind) {
    case Kind::Float: return f(static_cast<openvdb::FloatGrid&>(base));
    case Kind::Double: return f(static_cast<openvdb::DoubleGrid&>(base));
    case Kind::Vec3S: return f(static_cast<openvdb::Vec3SGrid&>(base));
    case Kind::Vec3D: return f(static_cast<openvdb::Vec3DGrid&>(base));
    case Kind::Stream: break;
    }
}

} // namespace

void
writeHandOver(const openvdb::GridPtrVec& grids, int fd)
{
    Writer w(fd);
    w.bytes(kMagic, sizeof(kMagic));
    w.value(std::uint64_t(grids.size()));
    for (const auto& grid : grids) {
        const Kind kind = kindOf(*grid);
        const std::string shell = kind == Kind::Stream ? streamOf(grid) : streamOf(grid->copyGridWithNewTree());
        w.value(std::uint64_t(kind));
        w.value(std::uint64_t(shell.size()));
        w.bytes(shell.data(), shell.size());
        withType(kind, *grid, [&](const auto& g) { writeTree(w, g); });
    }
    w.flush();
}

openvdb::GridPtrVec
readHandOver(int fd)
{
    const Reader r(fd);
    char magic[sizeof(kMagic)];
    std::uint64_t count = 0, offset = 0;
    r.read(offset, magic, sizeof(magic));
    if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) throw std::runtime_error("grid hand-over: not a hand-over");
    r.read(offset += sizeof(magic), &count, sizeof(count));
    offset += sizeof(count);
    openvdb::GridPtrVec grids;
    for (std::uint64_t g = 0; g < count; ++g) {
        std::uint64_t kind = 0, bytes = 0;
        r.read(offset, &kind, sizeof(kind));
        r.read(offset + sizeof(kind), &bytes, sizeof(bytes));
        offset += sizeof(kind) + sizeof(bytes);
        if (kind > std::uint64_t(Kind::Vec3D) || bytes > r.size() - offset) throw std::runtime_error("grid hand-over: damaged");
        std::string shell(bytes, '\0');
        r.read(offset, shell.data(), shell.size());
        offset += bytes;
        openvdb::GridBase::Ptr grid = gridOfStream(shell);
        if (Kind(kind) != Kind::Stream && kindOf(*grid) != Kind(kind)) throw std::runtime_error("grid hand-over: damaged");
        withType(Kind(kind), *grid, [&](auto& typed) { offset = readTree(r, offset, typed); });
        grids.push_back(grid);
    }
    return grids;
}

} // namespace zeta
