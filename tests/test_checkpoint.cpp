// Checkpoints (srse-files(5)): exact resume, byte-stable saves, and a loader that rejects every
// corrupted, truncated or hostile file with a clear error instead of crashing or allocating
// without bound.
#include <catch2/catch.hpp>

#include <malloc.h>
#include <sys/resource.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <new>

#include "io/checkpoint.hpp"
#include "run/animat.hpp"
#include "run/plugin_loader.hpp"
#include "srse/rng.hpp"
#include "srse/types.hpp"
#include "test_support.hpp"

using namespace srse;
namespace fs = std::filesystem;

// --- allocation accounting: the live heap bytes and their peak, for the hostile-size test ----
// Under AddressSanitizer the sanitizer owns operator new (and aborts on an oversized request by
// itself), so the accounting is compiled only into the plain build.
#if defined(__SANITIZE_ADDRESS__)
#define SRSE_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang's way of saying it
#define SRSE_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef SRSE_COUNT_ALLOCATIONS
#define SRSE_COUNT_ALLOCATIONS 1
#endif
namespace {
std::atomic<std::size_t> g_live{0}, g_peak{0};
}  // namespace
#if SRSE_COUNT_ALLOCATIONS
void* operator new(std::size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  const std::size_t live = g_live += malloc_usable_size(p);
  std::size_t peak = g_peak;
  while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
  }
  return p;
}
void operator delete(void* p) noexcept {
  if (!p) return;
  g_live -= malloc_usable_size(p);
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
#endif

namespace {

RunConfig run_config(std::uint64_t seed, const fs::path& world) {
  RunConfig r;
  r.world_file = world.string();
  r.plugin = "grid-maze";
  r.seed = seed;
  r.trials = 6;
  r.goal = "end";
  r.goal_from_trial = 3;
  return r;
}

// A run driven step by step: trials 1-2 explore, 3-4 pursue the end; returns per-step hashes.
struct Driver {
  RunConfig run;
  std::unique_ptr<Animat> animat;
  explicit Driver(std::uint64_t seed, const Params& params = Params{},
                  const fs::path& world = test::latent_maze())
      : run(run_config(seed, world)) {
    animat = std::make_unique<Animat>(WorldSource::open(world), WorldParams{}, params, seed);
  }
  TrialSpec spec_for(std::uint64_t trial) const {
    TrialSpec s;
    s.rewarded = trial >= run.goal_from_trial;
    s.max_steps = 3000;
    return s;
  }
  // One protocol step: start a trial, take a step, or end a trial. False when the run is over.
  bool advance(Animat& a) {
    if (!a.in_trial()) {
      if (a.trials_done() >= run.trials) return false;
      a.begin_trial(spec_for(a.trials_done() + 1));
    } else if (a.trial_over()) {
      a.end_trial();
    } else {
      a.step();
    }
    return true;
  }
  std::vector<std::uint64_t> hashes_from(Animat& a) {
    std::vector<std::uint64_t> out;
    while (advance(a)) out.push_back(a.state_hash());
    return out;
  }
};

std::string checkpoint_at(Driver& d, std::size_t k, std::vector<std::uint64_t>& before) {
  for (std::size_t i = 0; i < k && d.advance(*d.animat); ++i) before.push_back(d.animat->state_hash());
  return encode_checkpoint(d.run, *d.animat);
}

}  // namespace

TEST_CASE("the same seed twice: identical per-step hash sequences over 1000+ steps") {
  Driver a(9), b(9);
  a.run.trials = b.run.trials = 30;
  const auto ha = a.hashes_from(*a.animat), hb = b.hashes_from(*b.animat);
  REQUIRE(ha.size() > 1000);
  CHECK(ha == hb);
}

TEST_CASE("checkpoint at step k, restore into a fresh animat: identical continuation") {
  Driver reference(21);
  const auto full = reference.hashes_from(*reference.animat);
  REQUIRE(full.size() > 600);
  // Find a trial boundary: the protocol step that ends trial 1.
  std::size_t boundary = 0;
  {
    Driver d(21);
    for (std::size_t i = 0; d.advance(*d.animat); ++i)
      if (!d.animat->in_trial()) {
        boundary = i + 1;
        break;
      }
  }
  std::vector<std::size_t> ks = {0, 1, 2, boundary, 17, 499};
  Rng rng(4, 4);
  for (int i = 0; i < 20; ++i) ks.push_back(uniform_below(rng, static_cast<std::uint32_t>(full.size())));
  for (std::size_t k : ks) {
    INFO("k = " << k);
    Driver d(21);
    std::vector<std::uint64_t> before;
    const std::string image = checkpoint_at(d, k, before);
    const Checkpoint c = decode_checkpoint(image);
    auto resumed = restore_animat(c);
    CHECK(resumed->state_hash() == d.animat->state_hash());
    Driver cont(21);
    const auto after = cont.hashes_from(*resumed);
    before.insert(before.end(), after.begin(), after.end());
    CHECK(before == full);
  }
}

TEST_CASE("differentiation on (aliased maze): a mid-run checkpoint resumes bit-identically") {
  // Hypotheses are judged, discarded and differentiated (temporal tokens, studies, reused ids)
  // on both sides of the checkpoint, so every part of the management state is carried over.
  Params p;
  p.differentiation = true;
  const fs::path maze = test::source_dir() / "worlds" / "aliased-corridors.maze";
  const auto driver = [&] {
    Driver d(7, p, maze);
    d.run.trials = 8;
    return d;
  };
  Driver reference = driver();
  const auto full = reference.hashes_from(*reference.animat);
  const Agent& end = reference.animat->agent();
  INFO("steps " << full.size() << ", differentiated " << end.differentiated_count() << ", discarded "
                << end.discarded_count());
  REQUIRE(end.differentiated_count() > 0);
  REQUIRE(end.discarded_count() > 0);
  // The first k after which the run has differentiated, discarded and still studies something.
  std::size_t k = 0;
  std::uint64_t differentiated_at_k = 0, removed_at_k = 0;
  {
    Driver d = driver();
    for (; d.advance(*d.animat); ++k) {
      const Agent& a = d.animat->agent();
      if (a.differentiated_count() > 0 && a.discarded_count() > 0 && !a.studies().empty() &&
          !a.signs().temporal_tokens().empty() && !a.hypotheses().free_ids().empty()) {
        differentiated_at_k = a.differentiated_count();
        removed_at_k = a.discarded_count();
        ++k;
        break;
      }
    }
  }
  REQUIRE(differentiated_at_k > 0);
  INFO("checkpoint after " << k << " protocol steps");
  REQUIRE(k < full.size());
  for (std::size_t at : {k, (k + full.size()) / 2}) {
    INFO("at " << at);
    Driver d = driver();
    std::vector<std::uint64_t> before;
    const std::string image = checkpoint_at(d, at, before);
    auto resumed = restore_animat(decode_checkpoint(image));
    CHECK(resumed->state_hash() == d.animat->state_hash());
    CHECK(resumed->agent().studies() == d.animat->agent().studies());
    Driver cont = driver();
    const auto after = cont.hashes_from(*resumed);
    before.insert(before.end(), after.begin(), after.end());
    CHECK(before == full);
    // Management went on after the checkpoint, so the comparison covered it.
    CHECK(resumed->agent().differentiated_count() == end.differentiated_count());
    CHECK(resumed->agent().discarded_count() == end.discarded_count());
  }
  CHECK(end.differentiated_count() > differentiated_at_k);
  CHECK(end.discarded_count() > removed_at_k);
}

TEST_CASE("save, load, save gives identical bytes") {
  Driver d(5);
  std::vector<std::uint64_t> unused;
  for (std::size_t k : {0u, 40u, 700u}) {
    const std::string image = checkpoint_at(d, k, unused);
    const auto restored = restore_animat(decode_checkpoint(image));
    CHECK(encode_checkpoint(d.run, *restored) == image);
  }
}

namespace {

std::string rejection(std::string_view image) {
  try {
    restore_animat(decode_checkpoint(image));
  } catch (const FormatError& e) {
    return e.what();
  } catch (const PluginError& e) {
    return std::string("plugin error: ") + e.what();
  }
  return "";
}

std::string sample_checkpoint() {
  Driver d(3);
  std::vector<std::uint64_t> unused;
  return checkpoint_at(d, 900, unused);  // mid-way through a valenced trial: a DPM, goals, ...
}

}  // namespace

TEST_CASE("every single-bit flip in the header and in 2,000 payload positions is rejected") {
  const std::string image = sample_checkpoint();
  std::string_view payload;
  const FrameHeader h = decode_frame(image, kCheckpointMagic, payload);
  const std::size_t header = h.header_length;
  std::size_t rejected = 0;
  for (std::size_t bit = 0; bit < header * 8; ++bit) {
    std::string bad = image;
    bad[bit / 8] ^= static_cast<char>(1 << (bit % 8));
    const std::string why = rejection(bad);
    INFO("header bit " << bit << ": " << why);
    REQUIRE_FALSE(why.empty());
    const bool named = why.rfind("magic:", 0) == 0 || why.rfind("version:", 0) == 0 ||
                       why.rfind("checksum:", 0) == 0 || why.rfind("size:", 0) == 0 ||
                       why.rfind("header:", 0) == 0;
    REQUIRE(named);
    ++rejected;
  }
  Rng rng(77, 1);
  for (int i = 0; i < 2000; ++i) {
    const std::size_t pos = header + uniform_below(rng, static_cast<std::uint32_t>(payload.size()));
    std::string bad = image;
    bad[pos] ^= static_cast<char>(1 << uniform_below(rng, 8));
    const std::string why = rejection(bad);
    INFO("payload byte " << pos << ": " << why);
    REQUIRE(why.rfind("checksum: the payload checksum", 0) == 0);
    ++rejected;
  }
  WARN("bit flips rejected: " << rejected << " (" << header * 8 << " header, 2000 payload)");
}

TEST_CASE("every truncation length is rejected") {
  const std::string image = sample_checkpoint();
  for (std::size_t n = 0; n < image.size(); ++n) {
    const std::string why = rejection(std::string_view(image).substr(0, n));
    INFO("length " << n << ": " << why);
    REQUIRE((why.rfind("size:", 0) == 0 || why.rfind("header:", 0) == 0 ||
             why.rfind("magic:", 0) == 0));
  }
  CHECK(rejection(image + "x").rfind("size:", 0) == 0);  // trailing bytes too
}

TEST_CASE("hostile sizes inside a payload with a valid checksum cannot force a large allocation") {
  const std::string image = sample_checkpoint();
  std::string_view payload_view;
  FrameHeader h = decode_frame(image, kCheckpointMagic, payload_view);
  const std::string payload(payload_view);
  std::size_t tried = 0, rejected = 0;
  std::size_t worst = 0;
  // Overwrite every 8-byte window with hostile counts and re-frame with valid checksums.
  for (std::size_t pos = 0; pos + 8 <= payload.size(); pos += 3) {
    for (std::uint64_t hostile : {std::uint64_t(~0ull), std::uint64_t(1) << 40, std::uint64_t(payload.size())}) {
      std::string bad = payload;
      for (int b = 0; b < 8; ++b) bad[pos + b] = static_cast<char>(hostile >> (8 * b));
      const std::string framed = encode_frame(h, bad);
      const std::size_t base = g_live;
      g_peak = base;
      const std::string why = rejection(framed);
      worst = std::max(worst, g_peak - base);
      ++tried;
      rejected += !why.empty();
    }
  }
  WARN("hostile payloads: " << tried << " tried, " << rejected << " rejected; peak extra heap "
                            << worst << " bytes for a " << image.size() << "-byte file");
  // Many overwrites land in values any state may hold (a counter, a Cm) and are accepted; the
  // point is that none may make the loader allocate beyond a small multiple of the file.
  if (SRSE_COUNT_ALLOCATIONS) CHECK(worst < 64 * image.size() + (1u << 20));
  CHECK(rejected > 0);
}

TEST_CASE("a future format, another plugin or version, or a changed world: rejected by name") {
  const std::string image = sample_checkpoint();
  std::string_view payload;
  FrameHeader h = decode_frame(image, kCheckpointMagic, payload);
  auto reframed = [&](FrameHeader x) { return encode_frame(x, payload); };

  FrameHeader future = h;
  future.format_version = kFormatVersion + 1;
  CHECK_THAT(rejection(reframed(future)),
             Catch::Matchers::StartsWith("version: format version " +
                                         std::to_string(kFormatVersion + 1) + " is newer"));
  // Checkpoints older than format 4 predate hypothesis management and are refused by name.
  for (std::uint32_t old = 1; old < kFormatVersion; ++old) {
    FrameHeader before = h;
    before.format_version = old;
    CHECK(rejection(reframed(before)) ==
          "version: checkpoint format version " + std::to_string(old) + ", this srse reads " +
              std::to_string(kFormatVersion) +
              ": resume it with the srse that wrote it, or run it again (srse-files(5), format "
              "version: the same run)");
  }

  FrameHeader other = h;
  other.plugin_name = "no-such-world";
  CHECK_THAT(rejection(reframed(other)), Catch::Matchers::Contains("no-such-world: not found"));

  FrameHeader version = h;
  version.plugin_version = "0.9.0";
  CHECK_THAT(rejection(reframed(version)),
             Catch::Matchers::StartsWith("plugin: written by grid-maze 0.9.0, this is grid-maze 1.2.0"));

  FrameHeader world = h;
  world.world_hash ^= 1;
  CHECK_THAT(rejection(reframed(world)), Catch::Matchers::StartsWith("world: ") &&
                                             Catch::Matchers::Contains("has changed"));

  FrameHeader replay = h;
  replay.magic = std::string(kReplayMagic);
  CHECK_THAT(rejection(reframed(replay)), Catch::Matchers::StartsWith("magic: this is a replay file"));
}

namespace {

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::uint64_t text_hash(const std::string& text) {
  StateHasher h;
  h.bytes(text.data(), text.size());
  return h.value();
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

}  // namespace

// A world file edited between two runs in one process (the path the same, the bytes not): each
// animat's checkpoints carry the hash of the bytes its own world was made from, whichever source
// was opened last at that path, and a restored animat keeps the source it checked.
TEST_CASE("each animat's checkpoint carries its own world file's hash, not the last opened at its path") {
  const test::PrivateDir tmp;
  const fs::path maze = fs::path(tmp.path) / "w.maze";
  const std::string first = file_text(test::latent_maze());
  const std::string second = file_text(test::source_dir() / "worlds" / "latent-33-detour.maze");
  REQUIRE(text_hash(first) != text_hash(second));
  write_text(maze, first);
  Animat a(WorldSource::open(maze), {}, Params{}, 1);
  write_text(maze, second);
  Animat b(WorldSource::open(maze), {}, Params{}, 1);
  CHECK(a.source().hash() == text_hash(first));
  CHECK(header_for(a).world_hash == text_hash(first));
  CHECK(header_for(b).world_hash == text_hash(second));
  for (Animat* x : {&a, &b}) x->run_trial(TrialSpec{});

  // a's checkpoint names w.maze, which holds the second maze now: refused; restored from a copy
  // of the first, the animat's source is the copy, and what it writes keeps the copy's hash when
  // the copy changes afterwards.
  RunConfig run = run_config(1, maze);
  const Checkpoint c = decode_checkpoint(encode_checkpoint(run, a));
  CHECK(c.header.world_hash == text_hash(first));
  CHECK_THROWS_WITH(restore_animat(c), Catch::Contains("has changed since the file was written"));
  const fs::path copy = fs::path(tmp.path) / "copy.maze";
  write_text(copy, first);
  const std::unique_ptr<Animat> restored = restore_animat(c, copy);
  CHECK(restored->source().world_file() == copy);
  CHECK(restored->state_hash() == a.state_hash());
  write_text(copy, second);
  Animat other(WorldSource::open(copy), {}, Params{}, 1);
  CHECK(header_for(*restored).world_hash == text_hash(first));
  CHECK(header_for(other).world_hash == text_hash(second));
}

TEST_CASE("a checkpoint write that fails midway leaves the previous checkpoint intact") {
  const test::PrivateDir tmp;
  const fs::path dir = tmp.path;
  const fs::path file = dir / "run.srck";
  Driver d(8);
  std::vector<std::uint64_t> unused;
  const std::string first = checkpoint_at(d, 50, unused);
  write_checkpoint(file, first);
  const std::string second = checkpoint_at(d, 400, unused);
  REQUIRE(second.size() > 4096);

  // The file-size limit makes the kernel refuse the write past 4 KiB (EFBIG), also for root.
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  getrlimit(RLIMIT_FSIZE, &old);
  rlimit small = old;
  small.rlim_cur = 4096;
  setrlimit(RLIMIT_FSIZE, &small);
  CHECK_THROWS_WITH(write_checkpoint(file, second), Catch::Matchers::Contains("write failed"));
  setrlimit(RLIMIT_FSIZE, &old);

  CHECK(read_file(file) == first);
  CHECK(restore_animat(read_checkpoint(file))->state_hash() != 0);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 1);  // no temporary left behind
}
