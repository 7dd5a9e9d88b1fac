#include "aquavis/digest/sha256.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace aquavis::digest {
namespace {

std::string HexOf(const std::string& bytes, Sha256::Implementation impl) {
  Sha256 h(impl);
  h.Update(bytes);
  const Sha256Digest d = h.Final();
  return Hex({reinterpret_cast<const char*>(d.data()), d.size()});
}

// FIPS 180-4's examples (NIST CSRC "SHA256.pdf", "SHA256 two blocks") and the million 'a'.
TEST(Sha256Test, TheSpecsExamplesOnBothImplementations) {
  for (const auto impl :
       {Sha256::Implementation::kPortable, Sha256::Implementation::kShaExtensions}) {
    EXPECT_EQ(HexOf("", impl), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(HexOf("abc", impl),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(HexOf("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", impl),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(HexOf(std::string(1000000, 'a'), impl),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  }
}

// The two implementations agree on every length around the block and padding boundaries and on
// random contents fed in random pieces.
TEST(Sha256Test, ThePortableAndExtensionRoundsAgreeOnRandomInputFedInPieces) {
  if (!Sha256::HasShaExtensions()) GTEST_SKIP() << "this CPU has no SHA extensions";
  std::mt19937_64 rng(29);
  for (std::size_t n = 0; n < 300; ++n) {
    std::string bytes(n < 200 ? n : 1000 + rng() % 70000, '\0');
    for (char& c : bytes) c = static_cast<char>(rng());
    Sha256 a(Sha256::Implementation::kPortable), b(Sha256::Implementation::kShaExtensions);
    ASSERT_EQ(b.implementation(), Sha256::Implementation::kShaExtensions);
    std::size_t at = 0;
    while (at < bytes.size()) {
      const std::size_t piece = std::min<std::size_t>(bytes.size() - at, rng() % 150);
      a.Update(bytes.data() + at, piece);
      b.Update(bytes.data() + at, piece);
      at += piece;
    }
    EXPECT_EQ(a.Final(), b.Final()) << "length " << bytes.size();
  }
}

TEST(Sha256Test, OneBitChangesTheDigest) {
  std::string bytes(4096, 'x');
  const std::string before = Sha256Bytes(bytes);
  bytes[2000] ^= 1;
  EXPECT_NE(Sha256Bytes(bytes), before);
  EXPECT_EQ(before.size(), 32u);
}

}  // namespace
}  // namespace aquavis::digest
