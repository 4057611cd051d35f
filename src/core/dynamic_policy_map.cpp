#include "core/dynamic_policy_map.hpp"

#include <algorithm>

#include "core/sign_table.hpp"
#include <cmath>
#include <stdexcept>

namespace srse {

namespace {
constexpr std::uint32_t kArity = 4;  // of the frontier heap
}  // namespace

void DynamicPolicyMap::clear() {
  goal_ = kNone;
  settled_.clear();
  for (const Entry& e : heap_) cold_[e.sign].heap_pos = kNone;
  heap_.clear();
  max_level_ = 0;
  arcs_examined_ = 0;
  strictly_increasing_ = false;
  if (++epoch_ >= (1u << 31)) {  // the tags would overflow: no sign is on any map
    for (Hot& h : hot_) h.tag = 0;
    epoch_ = 1;
  }
}

double DynamicPolicyMap::built_cost(HypothesisId h) const {
  if (!built() || h >= synced_) return std::nan("");
  // Every arc of h holds the same Ce (a construction reads them together, see apply_changes).
  double ce = std::nan("");
  for_each_arc_of(h, [&](ArcRef a) {
    if (std::isnan(ce) && examined(a)) ce = pool_[seg_[a.node].begin + a.slot].ce;
  });
  return std::isfinite(ce) ? ce : std::nan("");
}

bool DynamicPolicyMap::arc_reached(HypothesisId h) const {
  if (!built() || h >= synced_) return false;
  bool any = false;
  for_each_arc_of(h, [&](ArcRef a) { any = any || reached(a.node); });
  return any;
}

bool DynamicPolicyMap::stale(const HypothesisStore& store, const SignTable* signs) const {
  if (signs == nullptr || !signs->has_conjunctions()) return regression_;
  return !regression_ || synced_ != store.id_end() || signs_synced_ != signs->size();
}

void DynamicPolicyMap::list_change(HypothesisId h) {
  changed_[h] = 1;
  changes_.push_back(h);
}

// ---- the copy of the graph: one pool, a segment per sign in sign order ---------------------
//
// A sign's arcs are contiguous, and signs follow each other in id order, as in a compressed
// sparse row graph; each segment has room to grow. A segment that fills up moves to the end of
// the pool with twice the room; when the space so abandoned would exceed half the pool, the
// pool is laid out again in sign order instead. Appending is amortised O(1).

void DynamicPolicyMap::lay_out(SignId roomy, std::uint32_t room) {
  std::vector<InArc> pool;
  std::size_t total = 0;
  for (std::size_t s = 0; s < seg_.size(); ++s) {
    const std::uint32_t size = seg_[s].size;
    total += std::max<std::size_t>(size + size / 4 + 2, s == roomy ? room : 0);
  }
  pool.resize(total);
  std::uint32_t begin = 0;
  for (std::size_t s = 0; s < seg_.size(); ++s) {
    Segment& g = seg_[s];
    std::copy_n(pool_.begin() + g.begin, g.size, pool.begin() + begin);
    g.begin = begin;
    g.capacity = std::max<std::uint32_t>(g.size + g.size / 4 + 2, s == roomy ? room : 0);
    begin += g.capacity;
  }
  pool_.swap(pool);
  abandoned_ = 0;
}

std::uint32_t DynamicPolicyMap::append(SignId s2, const InArc& arc) {
  if (seg_[s2].size == seg_[s2].capacity) {
    const std::uint32_t room = std::max<std::uint32_t>(4, 2 * seg_[s2].capacity);
    if (abandoned_ + seg_[s2].capacity > pool_.size() / 2) {
      lay_out(s2, room);
    } else {
      Segment& g = seg_[s2];
      const auto begin = static_cast<std::uint32_t>(pool_.size());
      pool_.resize(pool_.size() + room);
      std::copy_n(pool_.begin() + g.begin, g.size, pool_.begin() + begin);
      abandoned_ += g.capacity;
      g.begin = begin;
      g.capacity = room;
    }
  }
  Segment& g = seg_[s2];
  pool_[g.begin + g.size] = arc;
  return g.size++;
}

bool DynamicPolicyMap::sync(const HypothesisStore& store, const std::vector<double>& response_cost,
                            std::size_t sign_count, const SignTable* signs) {
  if (stale(store, signs)) {
    // Hypotheses added (ids past the copy's): their arcs are added where that needs no new
    // node; otherwise, as after new signs, the copy is made afresh.
    if (regression_ && signs != nullptr && signs_synced_ == signs->size() && synced_ < store.id_end() &&
        regress_added(store, response_cost, *signs))
      return false;
    forget_graph();
    if (signs != nullptr && signs->has_conjunctions()) {
      regress(store, response_cost, *signs);
      return true;
    }
  }
  // Ids below synced_ are copied (or were free when the copy was made: a hypothesis added under
  // a reused id is announced by forget_graph(), see Agent); the copy skips free ids.
  const std::size_t n = store.id_end();
  for (std::size_t h = synced_; h < n; ++h)  // a sign the caller did not count (defensive)
    if (store.alive(static_cast<HypothesisId>(h)))
      sign_count = std::max<std::size_t>(sign_count, store[static_cast<HypothesisId>(h)].s2 + std::size_t{1});
  if (hot_.size() < sign_count) {
    hot_.resize(sign_count);
    cold_.resize(sign_count);
    seg_.resize(sign_count, Segment{static_cast<std::uint32_t>(pool_.size()), 0, 0});
  }
  if (synced_ >= n) return false;
  slot_.resize(n, kNone);
  target_.resize(n, kNone);
  changed_.resize(n, 0);
  if (synced_ == 0) {  // the first copy: each segment sized for its arcs, in one layout
    std::vector<std::uint32_t> count(seg_.size(), 0);
    for (std::size_t h = 0; h < n; ++h)
      if (store.alive(static_cast<HypothesisId>(h))) ++count[store[static_cast<HypothesisId>(h)].s2];
    std::uint32_t begin = 0;
    for (std::size_t s = 0; s < seg_.size(); ++s) {
      seg_[s] = Segment{begin, 0, count[s] + count[s] / 4 + 2};
      begin += seg_[s].capacity;
    }
    pool_.assign(begin, InArc{});
    abandoned_ = 0;
  }
  for (std::size_t h = synced_; h < n; ++h) {
    if (!store.alive(static_cast<HypothesisId>(h))) continue;
    const Hypothesis& hyp = store[static_cast<HypothesisId>(h)];
    target_[h] = hyp.s2;
    slot_[h] = append(hyp.s2, InArc{hyp.s1, static_cast<HypothesisId>(h), arc_cost(hyp, response_cost)});
  }
  synced_ = n;
  return false;
}

void DynamicPolicyMap::forget_graph() {
  clear();
  pool_.clear();
  seg_.clear();
  abandoned_ = 0;
  hot_.clear();
  cold_.clear();
  slot_.clear();
  target_.clear();
  changed_.clear();
  changes_.clear();
  synced_ = 0;
  regression_ = false;
  signs_synced_ = 0;
  node_items_.clear();
  planning_sign_.clear();
  planning_by_sign_.clear();
  extra_.clear();
  out_.clear();
  nodes_by_current_.clear();
  signs_by_current_.clear();
  node_of_.clear();
}

void DynamicPolicyMap::apply_changes(const HypothesisStore& store,
                                     const std::vector<double>& response_cost, bool settled_too) {
  std::size_t keep = 0;
  for (HypothesisId h : changes_) {
    // An arc into a settled sign keeps its Ce; so, that a hypothesis has one Ce in a map, do
    // its other arcs (they are all read at the next construction).
    bool into_settled = false;
    if (!settled_too) for_each_arc_of(h, [&](ArcRef a) { into_settled = into_settled || reached(a.node); });
    if (into_settled) {
      changes_[keep++] = h;
      continue;
    }
    const double ce = arc_cost(store[h], response_cost);
    for_each_arc_of(h, [&](ArcRef a) { pool_[seg_[a.node].begin + a.slot].ce = ce; });
    changed_[h] = 0;
  }
  changes_.resize(keep);
}

// ---- the frontier: a 4-ary heap over (Pv, sign) with decrease-key -------------------------

void DynamicPolicyMap::sift_up(std::uint32_t i) {
  const Entry e = heap_[i];
  while (i > 0) {
    const std::uint32_t parent = (i - 1) / kArity;
    if (!before(e, heap_[parent])) break;
    heap_[i] = heap_[parent];
    cold_[heap_[i].sign].heap_pos = i;
    i = parent;
  }
  heap_[i] = e;
  cold_[e.sign].heap_pos = i;
}

void DynamicPolicyMap::sift_down(std::uint32_t i) {
  const Entry e = heap_[i];
  const auto n = static_cast<std::uint32_t>(heap_.size());
  for (;;) {
    const std::uint32_t first = kArity * i + 1;
    if (first >= n) break;
    std::uint32_t best = first;
    const std::uint32_t end = std::min(first + kArity, n);
    for (std::uint32_t c = first + 1; c < end; ++c)
      if (before(heap_[c], heap_[best])) best = c;
    if (!before(heap_[best], e)) break;
    heap_[i] = heap_[best];
    cold_[heap_[i].sign].heap_pos = i;
    i = best;
  }
  heap_[i] = e;
  cold_[e.sign].heap_pos = i;
}

void DynamicPolicyMap::heap_push_or_decrease(SignId s) {
  const std::uint32_t pos = cold_[s].heap_pos;
  if (pos == kNone) {
    heap_.push_back(Entry{hot_[s].pv, s});
    sift_up(static_cast<std::uint32_t>(heap_.size() - 1));
  } else {
    heap_[pos].pv = hot_[s].pv;
    sift_up(pos);
  }
}

SignId DynamicPolicyMap::heap_pop() {
  const SignId top = heap_.front().sign;
  cold_[top].heap_pos = kNone;
  const Entry last = heap_.back();
  heap_.pop_back();
  if (!heap_.empty()) {
    heap_[0] = last;
    sift_down(0);
  }
  return top;
}

// ---- construction -------------------------------------------------------------------------

void DynamicPolicyMap::reach(SignId s, double pv, std::uint32_t level, HypothesisId arc, SignId next) {
  hot_[s] = Hot{pv, open_tag(), arc};
  cold_[s].level = level;
  cold_[s].next = next;
}

void DynamicPolicyMap::start(SignId goal, const HypothesisStore& store,
                             const std::vector<double>& response_cost, std::size_t sign_count,
                             const SignTable* signs) {
  clear();
  ++builds_;
  sync(store, response_cost, sign_count, signs);
  apply_changes(store, response_cost, true);
  goal_ = goal;
  strictly_increasing_ = true;
  reach(goal, 0.0, 0, kNone, kNone);
  heap_push_or_decrease(goal);
}

// Settles the frontier's least (Pv, sign): equal Pv settles the lower sign id first, so the order
// is total. Each arc into it offers its source s1 the path through it (eqn 3: Ce summed along
// the path); an equal Pv goes to the lower hypothesis id while s1 is unsettled.
void DynamicPolicyMap::settle_next() {
  const SignId s2 = heap_pop();
  // The sign most likely settled next is the frontier's least now: start fetching its arcs
  // while this sign's are examined (a hint only; nothing depends on it).
  if (!heap_.empty()) {
    const Segment& next = seg_[heap_.front().sign];
    const char* arcs = reinterpret_cast<const char*>(pool_.data() + next.begin);
    const std::size_t bytes = std::min<std::size_t>(std::size_t{next.size} * sizeof(InArc), 1024);
    for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(arcs + b);
  }
  Hot& settling = hot_[s2];
  settling.tag = settled_tag();
  settled_.push_back(s2);
  const std::uint32_t level = cold_[s2].level;
  if (level > max_level_) max_level_ = level;
  const double pv = settling.pv;
  const std::uint32_t next_level = level + 1;
  const std::span<const InArc> into = arcs_into(s2);
  cold_[s2].examined = static_cast<std::uint32_t>(into.size());
  arcs_examined_ += into.size();
  const std::uint32_t open = open_tag();
  bool strict = true;
  for (const InArc& in : into) {
    const double ce = in.ce;
    // Cm = 0 (or so small that Ce overflows) is no arc at all: nothing is reached through it.
    if (!std::isfinite(ce)) continue;
    const double candidate = pv + ce;
    strict &= candidate > pv && candidate < kUnreached;
    Hot& t = hot_[in.s1];
    if ((t.tag >> 1) != epoch_) {
      t = Hot{candidate, open, in.id};
      cold_[in.s1].level = next_level;
      cold_[in.s1].next = s2;
      heap_.push_back(Entry{candidate, in.s1});
      sift_up(static_cast<std::uint32_t>(heap_.size() - 1));
    } else if (t.tag == open &&
               (candidate < t.pv ||
                (candidate == t.pv && (in.id < t.arc || (in.id == t.arc && s2 < cold_[in.s1].next))))) {
      // (An arc of the same hypothesis into another node: only when chaining through
      // conjunctive signs, where one prediction makes several nodes true.)
      const bool cheaper = candidate < t.pv;
      t.pv = candidate;
      t.arc = in.id;
      cold_[in.s1].level = next_level;
      cold_[in.s1].next = s2;
      if (cheaper) {
        const std::uint32_t pos = cold_[in.s1].heap_pos;
        heap_[pos].pv = candidate;
        sift_up(pos);
      }
    }
  }
  if (!strict) strictly_increasing_ = false;
}

bool DynamicPolicyMap::advance(const HypothesisStore& store, const std::vector<double>& response_cost,
                               std::size_t sign_count, std::uint64_t budget, const SignTable* signs) {
  if (!built()) return false;
  // A copy made afresh (chaining through conjunctive signs) numbers its nodes anew: the
  // construction begins again.
  if (const SignId goal = goal_; sync(store, response_cost, sign_count, signs))
    start(goal, store, response_cost, sign_count, signs);
  apply_changes(store, response_cost, false);  // settled signs keep the Ce they were examined with
  const std::size_t before_call = arcs_examined_;
  while (!heap_.empty()) {
    settle_next();
    if (budget != 0 && arcs_examined_ - before_call >= budget) break;
  }
  return heap_.empty();
}

void DynamicPolicyMap::build(SignId goal, const HypothesisStore& store,
                             const std::vector<double>& response_cost, std::size_t sign_count,
                             const SignTable* signs) {
  start(goal, store, response_cost, sign_count, signs);
  advance(store, response_cost, sign_count, 0, signs);
}

// ---- the incremental update -----------------------------------------------------------------
//
// Why it is exact. When every examined arc raises Pv strictly and finitely, build() settles the
// signs in ascending (Pv, sign), and the map it makes is the one solution of
//     (Pv(x), arc(x)) = lexicographic min over arcs h: x -> s2, s2 reached, Ce finite,
//                       of (Pv(s2) + Ce(h), h);   level(x) = level(s2 of arc(x)) + 1
// (the goal 0, level 0, no arc). update() restores that solution after some arcs changed:
// every sign whose best arc changed is unreached together with the signs whose best path ran
// through it (the subtree of best arcs), each of them is offered its arcs into the signs still
// settled, each changed arc into a settled sign is offered to its source, and a uniform-cost
// search from these offers settles what changed (an improved sign passes its improvement on
// to its sources; a sign whose level changed passes the level on along its best arcs). The
// settlement order is then the merge of the unchanged signs with the changed ones by
// (Pv, sign), and the counters are recounted. Anything that would break the premise makes it
// give up, and the caller builds in full.
bool DynamicPolicyMap::repair(const HypothesisStore& store) {
  if (++mark_epoch_ == 0) {  // the marks wrapped: forget them all
    for (Cold& c : cold_) c.mark = 0;
    mark_epoch_ = 1;
  }
  const std::size_t limit = settled_.size() / 4 + 16;  // past this a full build is as cheap
  scratch_.clear();
  if (!repair_lose(limit) || !repair_offer_settled(store) || !repair_search(limit)) return false;
  repair_order();
  return true;
}

namespace {
bool strict(double pv, double candidate) { return candidate > pv && candidate < DynamicPolicyMap::kUnreached; }
}  // namespace

void DynamicPolicyMap::repair_mark(SignId s) {
  if (cold_[s].mark != mark_epoch_) {
    cold_[s].mark = mark_epoch_;
    scratch_.push_back(s);
  }
}

// Offers x the path through arc h into node `to` at `candidate` with `level`.
void DynamicPolicyMap::repair_offer(SignId x, double candidate, std::uint32_t level, HypothesisId h,
                                    SignId to) {
  const Hot& t = hot_[x];
  const bool fresh = !on_map(x);
  if (t.tag == settled_tag() && cold_[x].mark == mark_epoch_) return;  // settled again already: final
  const bool better = fresh || candidate < t.pv ||
                      (candidate == t.pv && (h < t.arc || (h == t.arc && to < cold_[x].next)));
  const bool relevel = !better && h == t.arc && to == cold_[x].next && candidate == t.pv &&
                       level != cold_[x].level;
  if (!better && !relevel) return;
  reach(x, candidate, level, h, to);
  repair_mark(x);
  heap_push_or_decrease(x);
}

// 1. Unreaches every sign whose best arc changed, and the signs whose best path runs through it
// (into lost_); false past `limit` of them.
bool DynamicPolicyMap::repair_lose(std::size_t limit) {
  std::vector<SignId>& lost = lost_;
  lost.clear();
  auto lose = [&](SignId s) {
    repair_mark(s);
    hot_[s].tag = 0;
    lost.push_back(s);
  };
  for (HypothesisId h : changed_arcs_)
    for_each_arc_of(h, [&](ArcRef a) {
      const SignId s1 = pool_[seg_[a.node].begin + a.slot].s1;
      if (on_map(s1) && hot_[s1].arc == h && cold_[s1].next == a.node) lose(s1);
    });
  for (std::size_t i = 0; i < lost.size(); ++i) {
    for (const InArc& in : arcs_into(lost[i])) {
      if (on_map(in.s1) && hot_[in.s1].arc == in.id && cold_[in.s1].next == lost[i]) lose(in.s1);
    }
    if (lost.size() > limit) return false;
  }
  return true;
}

// 2. Offers from the signs still settled: to each lost sign its arcs into them, and to the
// source of each changed arc into them that arc. False where a path would not rise strictly.
// An arc (source, hypothesis, Ce) into node `to`, offered to its source; false where the
// premise fails (an unreached `to` is offered if it is settled below).
bool DynamicPolicyMap::repair_offer_arc(const InArc& in, SignId to) {
  if (!reached(to) || !std::isfinite(in.ce)) return true;
  const double pv2 = hot_[to].pv;
  const double candidate = pv2 + in.ce;
  if (!strict(pv2, candidate)) return false;
  repair_offer(in.s1, candidate, cold_[to].level + 1, in.id, to);
  return true;
}

bool DynamicPolicyMap::repair_offer_settled(const HypothesisStore& store) {
  const std::size_t lost_count = lost_.size();
  for (std::size_t i = 0; i < lost_count; ++i) {
    const SignId x = lost_[i];
    if (regression_) {
      for (const ArcRef& a : out_[x])
        if (!repair_offer_arc(pool_[seg_[a.node].begin + a.slot], a.node)) return false;
      continue;
    }
    for (const OutArc& out : store.from(x)) {
      if (out.id >= synced_) continue;
      if (!repair_offer_arc(arc_of(out.id), out.s2)) return false;
    }
  }
  for (HypothesisId h : changed_arcs_) {
    bool holds = true;
    for_each_arc_of(h, [&](ArcRef a) { holds = holds && repair_offer_arc(pool_[seg_[a.node].begin + a.slot], a.node); });
    if (!holds) return false;
  }
  return true;
}

// 3. Uniform-cost search over what changed; false past `limit` changed signs.
bool DynamicPolicyMap::repair_search(std::size_t limit) {
  while (!heap_.empty()) {
    const SignId u = heap_pop();
    hot_[u].tag = settled_tag();
    const double pv = hot_[u].pv;
    const std::uint32_t next_level = cold_[u].level + 1;
    for (const InArc& in : arcs_into(u)) {
      if (!std::isfinite(in.ce)) continue;
      const double candidate = pv + in.ce;
      if (!strict(pv, candidate)) return false;
      repair_offer(in.s1, candidate, next_level, in.id, u);
    }
    if (scratch_.size() > limit) return false;
  }
  return true;
}

// 4. The settlement order: the unchanged signs, merged with the changed ones now reached; and
// 5. the counters, as a build would count them (every arc into a settled sign is examined).
void DynamicPolicyMap::repair_order() {
  std::size_t keep = 0;
  for (SignId s : settled_)
    if (cold_[s].mark != mark_epoch_) settled_[keep++] = s;
  settled_.resize(keep);
  std::vector<SignId>& changed = lost_;
  changed.clear();
  for (SignId s : scratch_)
    if (reached(s)) changed.push_back(s);
  auto by_pv = [this](SignId a, SignId b) { return before(a, b); };
  std::sort(changed.begin(), changed.end(), by_pv);
  merged_.clear();
  merged_.reserve(settled_.size() + changed.size());
  std::merge(settled_.begin(), settled_.end(), changed.begin(), changed.end(),
             std::back_inserter(merged_), by_pv);
  settled_.swap(merged_);
  max_level_ = 0;
  arcs_examined_ = 0;
  for (SignId s : settled_) {
    Cold& c = cold_[s];
    c.examined = seg_[s].size;
    arcs_examined_ += c.examined;
    if (c.level > max_level_) max_level_ = c.level;
  }
}

bool DynamicPolicyMap::update(SignId goal, const HypothesisStore& store,
                              const std::vector<double>& response_cost, std::size_t sign_count,
                              const SignTable* signs) {
  if (!complete() || goal != goal_ || !strictly_increasing_ || stale(store, signs)) {
    build(goal, store, response_cost, sign_count, signs);
    return false;
  }
  const std::size_t first_new = synced_;
  sync(store, response_cost, sign_count, signs);
  changed_arcs_.assign(changes_.begin(), changes_.end());
  for (std::size_t h = first_new; h < synced_; ++h)
    if (target_[h] != kNone) changed_arcs_.push_back(static_cast<HypothesisId>(h));  // not free
  apply_changes(store, response_cost, true);
  if (changed_arcs_.size() > settled_.size() / 8 + 16 || !repair(store)) {
    build(goal, store, response_cost, sign_count, signs);
    return false;
  }
  ++builds_;
  ++repairs_;
  return true;
}

// ---- snapshots ------------------------------------------------------------------------------

DynamicPolicyMap::Snapshot DynamicPolicyMap::snapshot() const {
  Snapshot out;
  out.goal = goal_;
  settled_nodes().each([&out](const Node& n) { out.settled.push_back(n); });
  examined_arcs().each([&out](const auto& arc) { out.arcs.push_back(arc); });
  frontier_nodes().each([&out](const Node& n) { out.frontier.push_back(n); });
  out.max_level = built() ? max_level_ : 0;
  out.arcs_examined = built() ? arcs_examined_ : 0;
  out.builds = builds_;
  return out;
}

void DynamicPolicyMap::restore_loaded(const HypothesisStore& store,
                                      const std::vector<double>& response_cost, std::size_t sign_count,
                                      const SignTable* signs) {
  restore(loading_.take(), store, response_cost, sign_count, signs);
}

void DynamicPolicyMap::restore(const Snapshot& s, const HypothesisStore& store,
                               const std::vector<double>& response_cost, std::size_t sign_count,
                               const SignTable* signs) {
  // The copy of the graph is made afresh from the store (current Ce), aside: everything is
  // checked against it first, so that a rejected snapshot leaves the map as it was. The arcs
  // the map examined get back the Ce they were examined with, and are read again at the next
  // build.
  DynamicPolicyMap m;
  m.clear();  // tags of a fresh map's epoch: no node is on it
  m.sync(store, response_cost, sign_count, signs);
  const std::size_t nodes = std::max(m.node_count(), sign_count);
  const std::size_t hypothesis_count = store.id_end();
  const bool has_goal = s.goal != kNone;
  if (has_goal && s.goal >= sign_count) throw std::invalid_argument("DPM goal out of range");
  if (!has_goal && (!s.settled.empty() || !s.arcs.empty() || !s.frontier.empty()))
    throw std::invalid_argument("DPM without a goal has nodes");
  if (has_goal && (s.settled.empty() || s.settled[0].sign != s.goal))
    throw std::invalid_argument("DPM does not start at its goal");
  // A node's arc and the node it leads to (before this field, an arc led to its s2).
  const auto next_of = [&](const Node& n) {
    return n.next != kNone || n.arc == kNone ? n.next : store[n.arc].s2;
  };
  // Only a map that chains through conjunctive signs saves where an arc leads, and only for a
  // node with an arc.
  const auto check_next = [&](const Node& n) {
    if (n.next != kNone && (!m.regression_ || n.arc == kNone))
      throw std::invalid_argument("DPM node leads where it has no arc");
  };
  for (const Node& n : s.settled) check_next(n);
  for (const Node& n : s.frontier) check_next(n);
  std::vector<std::uint8_t> seen(nodes, 0);
  for (const Node& n : s.settled) {
    if (n.sign >= nodes || seen[n.sign]) throw std::invalid_argument("DPM node out of range");
    seen[n.sign] = 1;
    if (n.arc != kNone && (n.arc >= hypothesis_count || !store.alive(n.arc) || next_of(n) >= nodes))
      throw std::invalid_argument("DPM arc out of range");
  }
  SignId last_sign = kNone;
  for (const Node& n : s.frontier) {
    if (n.sign >= nodes || seen[n.sign] == 1 || (last_sign != kNone && n.sign <= last_sign))
      throw std::invalid_argument("DPM frontier out of range or order");
    last_sign = n.sign;
    if (n.arc == kNone || n.arc >= hypothesis_count || !store.alive(n.arc) || next_of(n) >= nodes)
      throw std::invalid_argument("DPM frontier arc out of range");
  }
  HypothesisId last = kNone;
  for (const auto& [h, cost] : s.arcs) {
    if (h >= hypothesis_count || !store.alive(h) || (last != kNone && h <= last))
      throw std::invalid_argument("DPM arc list out of range or order");
    if (std::isnan(cost)) throw std::invalid_argument("DPM arc cost is not a number");
    bool into_settled = false;
    if (h < m.synced_) m.for_each_arc_of(h, [&](ArcRef a) { into_settled = into_settled || seen[a.node] == 1; });
    if (!into_settled) throw std::invalid_argument("DPM arc into an unsettled sign");
    last = h;
  }
  m.builds_ = s.builds;
  m.hot_.resize(nodes);
  m.cold_.resize(nodes);
  if (has_goal) {
    m.goal_ = s.goal;
    for (const Node& n : s.settled) {
      m.reach(n.sign, n.pv, n.level, n.arc, next_of(n));
      m.hot_[n.sign].tag = m.settled_tag();
      m.settled_.push_back(n.sign);
    }
    for (const Node& n : s.frontier) m.reach(n.sign, n.pv, n.level, n.arc, next_of(n));
    for (const Node& n : s.frontier) m.heap_push_or_decrease(n.sign);
    std::vector<double> examined_cost(hypothesis_count, std::nan(""));
    for (const auto& [h, cost] : s.arcs) examined_cost[h] = cost;
    for (SignId sign : m.settled_) {
      const std::span<InArc> into = m.arcs_into(sign);
      std::uint32_t examined = 0;
      for (std::uint32_t i = 0; i < into.size(); ++i)
        if (!std::isnan(examined_cost[into[i].id])) examined = i + 1;
      // Arcs examined but not listed had no finite Ce then.
      for (std::uint32_t i = 0; i < examined; ++i) {
        const double cost = examined_cost[into[i].id];
        into[i].ce = std::isnan(cost) ? kUnreached : cost;
        m.note_cost_change(into[i].id);
      }
      m.cold_[sign].examined = examined;
    }
    m.max_level_ = s.max_level;
    m.arcs_examined_ = s.arcs_examined;
  }
  // The epoch and tags of this map go with it; its counters of repairs stay.
  const std::size_t repairs = repairs_;
  *this = std::move(m);
  repairs_ = repairs;
}

}  // namespace srse
