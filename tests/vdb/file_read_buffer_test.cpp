/// FileReadBuffer against std::ifstream on the same bytes: reads of every size, position
/// queries and seeks inside and outside its buffer, and the end of the file (a truncated
/// read fails the stream, which the VDB reader turns into a refusal).

#include "support/test_volumes.h"
#include "vdb/file_read_buffer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <istream>
#include <random>
#include <string>
#include <vector>

namespace zeta {
namespace file_read_buffer_test {

/// A file of @a bytes pseudo-random bytes in a scratch folder; returns its path.
std::string
randomFile(std::size_t bytes, std::vector<char>& content)
{
    std::mt19937 rng(5);
    content.resize(bytes);
    for (char& c : content) c = char(rng());
    const std::string path = test::scratchFolder() + "/bytes.bin";
    std::ofstream(path, std::ios::binary).write(content.data(), std::streamsize(content.size()));
    return path;
}

TEST(FileReadBuffer, ReadsTellsAndSeeksAsAFileStreamDoes)
{
    std::vector<char> content;
    const std::string path = randomFile(3 * FileReadBuffer::kBufferBytes + 12345, content);
    FileReadBuffer buffer(path);
    std::istream ours(&buffer);
    std::ifstream theirs(path, std::ios::binary);
    std::mt19937 rng(9);
    for (int n = 0; n < 3000; ++n) {
        const int op = int(rng() % 10);
        if (op < 6) {
            // Reads from one byte to past a whole buffer.
            const std::size_t size = op == 0 ? FileReadBuffer::kBufferBytes + rng() % 5000 : 1 + rng() % 3000;
            std::vector<char> a(size), b(size);
            ours.read(a.data(), std::streamsize(size));
            theirs.read(b.data(), std::streamsize(size));
            ASSERT_EQ(ours.gcount(), theirs.gcount()) << "read " << n;
            ASSERT_EQ(a, b) << "read " << n;
            if (!theirs) {
                ASSERT_FALSE(ours) << "the end of the file fails both";
                ours.clear();
                theirs.clear();
            }
        } else if (op < 8) {
            ASSERT_EQ(ours.tellg(), theirs.tellg()) << "tell " << n;
        } else {
            // Seeks near (inside the buffer) and far, forward and back, from each origin.
            const std::streamoff to = std::streamoff(rng() % content.size());
            const std::streamoff near = std::streamoff(rng() % 200) - 100;
            if (op == 8) {
                ours.seekg(to);
                theirs.seekg(to);
            } else {
                ours.seekg(near, std::ios::cur);
                theirs.seekg(near, std::ios::cur);
            }
            ASSERT_EQ(bool(ours), bool(theirs)) << "seek " << n;
            ours.clear();
            theirs.clear();
        }
    }
    ours.seekg(-10, std::ios::end);
    char tail[10];
    ours.read(tail, 10);
    EXPECT_EQ(std::string(tail, 10), std::string(content.end() - 10, content.end()));
}

TEST(FileReadBuffer, AReadPastTheEndFailsTheStreamWithWhatWasThere)
{
    std::vector<char> content;
    const std::string path = randomFile(100, content);
    FileReadBuffer buffer(path);
    std::istream in(&buffer);
    in.exceptions(std::ios::failbit | std::ios::badbit);
    std::vector<char> got(150);
    EXPECT_THROW(in.read(got.data(), 150), std::ios_base::failure);
    EXPECT_EQ(in.gcount(), 100);
    EXPECT_EQ(std::vector<char>(got.begin(), got.begin() + 100), content);
}

TEST(FileReadBuffer, AFileThatCannotBeOpenedIsNamed)
{
    const std::string path = test::scratchFolder() + "/missing.vdb";
    try {
        FileReadBuffer buffer(path);
        FAIL() << "opened a missing file";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
}

} // namespace file_read_buffer_test
} // namespace zeta
