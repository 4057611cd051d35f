// run/world_compat.cpp — the adapters for plugins of an earlier ABI, and the toolchain read from
// a library's symbols (world_compat.hpp).
#include "run/world_compat.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <utility>
#include <vector>

#include <elf.h>

namespace srse::compat {

// World as each earlier ABI declared it: the same virtual functions in the same order (the
// vtable), with today's types, which have not changed layout since (Overlay only grew at its
// end, and a plugin reads the part it knows). ABI 3 kept ABI 2's World. Not in an anonymous
// namespace: no class of this program derives from them, and a compiler that may assume it
// knows every derived class of a type local to this file turns calls of their pure virtual
// functions into calls of __cxa_pure_virtual.
namespace abi1 {
class World {
 public:
  virtual ~World() = default;
  virtual const WorldInfo& info() const = 0;
  virtual void reset(std::uint64_t seed) = 0;
  virtual void observe(std::vector<std::uint32_t>& tokens) const = 0;
  virtual void act(std::uint32_t response) = 0;
  virtual bool done() const = 0;
  virtual std::vector<std::uint8_t> save() const = 0;
  virtual void load(const std::vector<std::uint8_t>& bytes) = 0;
  virtual std::uint64_t state_hash() const = 0;
  virtual void render(Canvas& canvas, const Overlay& overlay) const = 0;
};
}  // namespace abi1

namespace abi2 {  // and ABI 3: legal_responses() between act() and done()
class World {
 public:
  virtual ~World() = default;
  virtual const WorldInfo& info() const = 0;
  virtual void reset(std::uint64_t seed) = 0;
  virtual void observe(std::vector<std::uint32_t>& tokens) const = 0;
  virtual void act(std::uint32_t response) = 0;
  virtual void legal_responses(std::vector<std::uint32_t>& responses) const = 0;
  virtual bool done() const = 0;
  virtual std::vector<std::uint8_t> save() const = 0;
  virtual void load(const std::vector<std::uint8_t>& bytes) = 0;
  virtual std::uint64_t state_hash() const = 0;
  virtual void render(Canvas& canvas, const Overlay& overlay) const = 0;
};
}  // namespace abi2

namespace abi4 {  // counters() after done()
class World {
 public:
  virtual ~World() = default;
  virtual const WorldInfo& info() const = 0;
  virtual void reset(std::uint64_t seed) = 0;
  virtual void observe(std::vector<std::uint32_t>& tokens) const = 0;
  virtual void act(std::uint32_t response) = 0;
  virtual void legal_responses(std::vector<std::uint32_t>& responses) const = 0;
  virtual bool done() const = 0;
  virtual void counters(std::vector<std::pair<std::string, std::uint64_t>>& counters) const = 0;
  virtual std::vector<std::uint8_t> save() const = 0;
  virtual void load(const std::vector<std::uint8_t>& bytes) = 0;
  virtual std::uint64_t state_hash() const = 0;
  virtual void render(Canvas& canvas, const Overlay& overlay) const = 0;
};
}  // namespace abi4

namespace abi5 {  // geometry() and poses() after render(); ABI 6 appended capability()
class World {
 public:
  virtual ~World() = default;
  virtual const WorldInfo& info() const = 0;
  virtual void reset(std::uint64_t seed) = 0;
  virtual void observe(std::vector<std::uint32_t>& tokens) const = 0;
  virtual void act(std::uint32_t response) = 0;
  virtual void legal_responses(std::vector<std::uint32_t>& responses) const = 0;
  virtual bool done() const = 0;
  virtual void counters(std::vector<std::pair<std::string, std::uint64_t>>& counters) const = 0;
  virtual std::vector<std::uint8_t> save() const = 0;
  virtual void load(const std::vector<std::uint8_t>& bytes) = 0;
  virtual std::uint64_t state_hash() const = 0;
  virtual void render(Canvas& canvas, const Overlay& overlay) const = 0;
  virtual void geometry(Geometry& geometry) const = 0;
  virtual void poses(std::vector<Pose>& poses) const = 0;
};
}  // namespace abi5

namespace {

using Ids = std::vector<std::uint32_t>;
using Counters = std::vector<std::pair<std::string, std::uint64_t>>;

// The calls below go to an object whose dynamic type the plugin defined, derived from the
// plugin's own srse::World, through a class of the same layout declared here: that is the whole
// point of an adapter, and what UBSan's vptr check (-fsanitize=vptr, part of undefined) reports
// as a call on an object of another type. It is turned off for these functions alone.
#if defined(__GNUC__)
#define SRSE_CALLS_OLD_VTABLE __attribute__((no_sanitize("vptr")))
#else
#define SRSE_CALLS_OLD_VTABLE
#endif

// Today's World over a world of an earlier ABI: what that ABI had is forwarded, what it did not
// have is World's default (which is exactly what a world of that ABI did), and it offers no
// capability (capabilities came with ABI 6).
template <class Old>
class Adapter final : public World {
 public:
  explicit Adapter(Old* old) : old_(old) {}
  SRSE_CALLS_OLD_VTABLE ~Adapter() override { delete old_; }  // the plugin's deleting destructor
  Adapter(const Adapter&) = delete;
  Adapter& operator=(const Adapter&) = delete;

  SRSE_CALLS_OLD_VTABLE const WorldInfo& info() const override { return old_->info(); }
  SRSE_CALLS_OLD_VTABLE void reset(std::uint64_t seed) override { old_->reset(seed); }
  SRSE_CALLS_OLD_VTABLE void observe(Ids& tokens) const override { old_->observe(tokens); }
  SRSE_CALLS_OLD_VTABLE void act(std::uint32_t response) override { old_->act(response); }
  SRSE_CALLS_OLD_VTABLE void legal_responses(Ids& responses) const override {
    if constexpr (requires(const Old& w, Ids& r) { w.legal_responses(r); }) old_->legal_responses(responses);
    else World::legal_responses(responses);
  }
  SRSE_CALLS_OLD_VTABLE bool done() const override { return old_->done(); }
  SRSE_CALLS_OLD_VTABLE void counters(Counters& counters) const override {
    if constexpr (requires(const Old& w, Counters& c) { w.counters(c); }) old_->counters(counters);
    else World::counters(counters);
  }
  SRSE_CALLS_OLD_VTABLE std::vector<std::uint8_t> save() const override { return old_->save(); }
  SRSE_CALLS_OLD_VTABLE void load(const std::vector<std::uint8_t>& bytes) override { old_->load(bytes); }
  SRSE_CALLS_OLD_VTABLE std::uint64_t state_hash() const override { return old_->state_hash(); }
  SRSE_CALLS_OLD_VTABLE void render(Canvas& canvas, const Overlay& overlay) const override {
    old_->render(canvas, overlay);
  }
  SRSE_CALLS_OLD_VTABLE void geometry(Geometry& geometry) const override {
    if constexpr (requires(const Old& w, Geometry& g) { w.geometry(g); }) old_->geometry(geometry);
    else World::geometry(geometry);
  }
  SRSE_CALLS_OLD_VTABLE void poses(std::vector<Pose>& poses) const override {
    if constexpr (requires(const Old& w, std::vector<Pose>& p) { w.poses(p); }) old_->poses(poses);
    else World::poses(poses);
  }

 private:
  Old* old_;  // owned; a raw pointer, so that its deletion is the one call above
};

// The factory as the plugin's ABI declared it: the same signature, returning that ABI's World
// (a std::unique_ptr is returned alike whatever it points to). The plugin defined it returning
// its own std::unique_ptr<srse::World>, the type of the same layout declared here: clang's
// -fsanitize=function (part of undefined) reports that call as one through a pointer of another
// type, and is turned off for this function alone.
#if defined(__clang__)
#define SRSE_CALLS_OLD_FACTORY __attribute__((no_sanitize("function")))
#else
#define SRSE_CALLS_OLD_FACTORY
#endif
template <class Old>
SRSE_CALLS_OLD_FACTORY std::unique_ptr<World> adapt(WorldFactory* factory, const WorldConfig& config) {
  using OldFactory = std::unique_ptr<Old>(const WorldConfig&);
  // Through void (*)(), the documented way to convert between function pointer types.
  auto* old_factory = reinterpret_cast<OldFactory*>(reinterpret_cast<void (*)()>(factory));
  Old* old = old_factory(config).release();
  if (old == nullptr) return nullptr;
  return std::make_unique<Adapter<Old>>(old);
}

}  // namespace

std::unique_ptr<World> create_world(std::uint32_t abi, WorldFactory* factory, const WorldConfig& config) {
  switch (abi) {
    case 1: return adapt<abi1::World>(factory, config);
    case 2:
    case 3: return adapt<abi2::World>(factory, config);
    case 4: return adapt<abi4::World>(factory, config);
    case 5: return adapt<abi5::World>(factory, config);
    default: return factory(config);  // kWorldAbi: the plugin's own object
  }
}

namespace {

// The names of the ELF file's symbols (the dynamic ones, defined and undefined, and those of its
// symbol table unless it is stripped), its DT_NEEDED libraries and the text of its .comment
// section; whatever lies outside the file is skipped.
struct ElfNames {
  std::vector<std::string> symbols, needed;
  std::string comment;
};

ElfNames read_elf_names(const std::filesystem::path& file) {
  ElfNames out;
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
  const auto fits = [&](std::uint64_t at, std::uint64_t n) { return at <= bytes.size() && n <= bytes.size() - at; };
  Elf64_Ehdr eh{};
  if (!fits(0, sizeof eh)) return out;
  std::memcpy(&eh, bytes.data(), sizeof eh);
  if (eh.e_shentsize != sizeof(Elf64_Shdr) || !fits(eh.e_shoff, std::uint64_t(eh.e_shnum) * sizeof(Elf64_Shdr)))
    return out;
  std::vector<Elf64_Shdr> sh(eh.e_shnum);
  std::memcpy(sh.data(), bytes.data() + eh.e_shoff, sh.size() * sizeof(Elf64_Shdr));
  // A NUL-terminated string at `offset` of section `s`, or "".
  const auto string_at = [&](std::size_t s, std::uint64_t offset) -> std::string {
    if (s >= sh.size() || offset >= sh[s].sh_size || !fits(sh[s].sh_offset, sh[s].sh_size)) return "";
    const char* p = bytes.data() + sh[s].sh_offset + offset;
    return std::string(p, strnlen(p, sh[s].sh_size - offset));
  };
  for (std::size_t i = 0; i < sh.size(); ++i) {
    const Elf64_Shdr& s = sh[i];
    if (!fits(s.sh_offset, s.sh_size)) continue;
    if (s.sh_type == SHT_DYNSYM || s.sh_type == SHT_SYMTAB) {
      for (std::uint64_t at = 0; at + sizeof(Elf64_Sym) <= s.sh_size; at += sizeof(Elf64_Sym)) {
        Elf64_Sym sym{};
        std::memcpy(&sym, bytes.data() + s.sh_offset + at, sizeof sym);
        if (std::string name = string_at(s.sh_link, sym.st_name); !name.empty()) out.symbols.push_back(std::move(name));
      }
    } else if (s.sh_type == SHT_DYNAMIC) {
      for (std::uint64_t at = 0; at + sizeof(Elf64_Dyn) <= s.sh_size; at += sizeof(Elf64_Dyn)) {
        Elf64_Dyn d{};
        std::memcpy(&d, bytes.data() + s.sh_offset + at, sizeof d);
        if (d.d_tag == DT_NEEDED) out.needed.push_back(string_at(s.sh_link, d.d_un.d_val));
      }
    } else if (s.sh_type == SHT_PROGBITS && string_at(eh.e_shstrndx, s.sh_name) == ".comment") {
      out.comment = string_at(i, 0);
    }
  }
  return out;
}

bool any_contains(const std::vector<std::string>& names, std::string_view part) {
  for (const auto& n : names)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

// libstdc++'s copy-on-write std::string, mangled as Ss: its members, or a reference to one.
bool refers_to_cow_string(const std::vector<std::string>& names) {
  for (const auto& n : names)
    if (n.rfind("_ZNSs", 0) == 0 || n.rfind("_ZNKSs", 0) == 0 || n.find("RKSs") != std::string::npos) return true;
  return false;
}

// "gcc-12" from "GCC: (Debian 12.2.0-14) 12.2.0", "clang-14" from "... clang version 14.0.6".
std::string compiler_of(const std::string& comment) {
  const auto major_after = [&](std::string_view marker, std::size_t from) -> std::string {
    const auto at = comment.find(marker, from);
    if (at == std::string::npos) return "";
    std::string digits;
    for (std::size_t i = at + marker.size(); i < comment.size() && comment[i] >= '0' && comment[i] <= '9'; ++i)
      digits += comment[i];
    return digits;
  };
  if (const std::string v = major_after("clang version ", 0); !v.empty()) return "clang-" + v;
  if (comment.rfind("GCC: ", 0) == 0) {
    const auto close = comment.find(") ");
    if (const std::string v = major_after(") ", close == std::string::npos ? 0 : close); !v.empty()) return "gcc-" + v;
  }
  return "unknown";
}

}  // namespace

std::string toolchain_from_symbols(const std::filesystem::path& file) {
  const ElfNames elf = read_elf_names(file);
  std::string fields;
  if (any_contains(elf.needed, "libstdc++.so")) {
    fields = "stdlib=libstdc++";
    const bool cxx11 = any_contains(elf.symbols, "__cxx11") || any_contains(elf.symbols, "B5cxx11");
    const bool cow = refers_to_cow_string(elf.symbols);
    if (cxx11 != cow) fields += std::string(" cxx11-abi=") + (cxx11 ? "1" : "0");  // else: cannot tell
    fields += std::string(" debug=") + (any_contains(elf.symbols, "St7__debug") ? "1" : "0");
  } else if (any_contains(elf.needed, "libc++.so")) {
    fields = "stdlib=libc++";
    if (any_contains(elf.symbols, "NSt3__1")) fields += " abi=1";
    else if (any_contains(elf.symbols, "NSt3__2")) fields += " abi=2";
  } else {
    fields = "stdlib=unknown";
  }
  return fields + " compiler=" + compiler_of(elf.comment);
}

std::string effective_toolchain(std::uint32_t abi, std::string_view exported, const std::filesystem::path& file) {
  if (abi < 3) return toolchain_from_symbols(file);
  std::string fingerprint(exported);
  if (fingerprint.find("stdlib=libstdc++") != std::string::npos && fingerprint.find(" debug=") == std::string::npos) {
    const std::string read = toolchain_from_symbols(file);
    const auto at = read.find(" debug=");
    if (at != std::string::npos) {
      const auto compiler = fingerprint.find(" compiler=");
      fingerprint.insert(compiler == std::string::npos ? fingerprint.size() : compiler, read.substr(at, 8));
    }
  }
  return fingerprint;
}

}  // namespace srse::compat
