// core/dpm_regression.cpp — the Dynamic Policy Map's copy of the graph when it chains through
// conjunctive and temporal signs (srse-model(7), THE DYNAMIC POLICY MAP, "Conjunctive and
// temporal signs").
//
// A node is a set of items, each a world token now or as it was some steps before: every sign
// is a node (its temporal token k@-d is the item (k, d)), and planning adds the nodes it needs
// (planning nodes). When s1 + r1 ->t s2 succeeds, t steps after s1 was active the items of s2
// hold, and so does every item of s1 shifted back by t. The hypothesis is an arc into every
// node N with the current items of s2 whose other items s2 and s1 cover, or are of lag t or
// more: its source holds s1's items and those others shifted forward by t — what had to hold
// when s1 was active. For N = s2 the source is s1 (the hypothesis's own arc).
//
// The source is a sign or a planning node. A planning node is made only as a node's own history
// (its items of lag t or more, t steps earlier, s1's among them), and only if at each lag its
// tokens are those of a sign (tokens the animat has perceived together; any other combination
// can never be active): so each sign leads to at most one planning node per lag of its items and
// delay, not to every combination of contexts that precede it.
//
// The planning nodes are numbered in the order of their items, after the signs, so that the copy
// is a function of the signs and hypotheses: made afresh, or grown by hypotheses that need no new
// node, it numbers its nodes alike.
#include "core/dynamic_policy_map.hpp"

#include <algorithm>

#include "core/sign_table.hpp"

namespace srse {

namespace {

using Item = DynamicPolicyMap::Item;

std::vector<Item> items_of(const SignTable& signs, SignId s) {
  std::vector<Item> out;
  for (TokenId t : signs.items(s)) {
    if (const TemporalToken* tt = signs.temporal(t)) out.push_back(Item{tt->base, tt->lag});
    else out.push_back(Item{t, 0});
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Item> current_items(const std::vector<Item>& items) {
  std::vector<Item> out;
  for (const Item& i : items)
    if (i.lag == 0) out.push_back(i);
  return out;
}

// The sign of the tokens of `items` at lag `lag`, or kNone.
SignId sign_at_lag(const SignTable& signs, const std::vector<Item>& items, std::uint32_t lag,
                   std::vector<TokenId>& scratch) {
  scratch.clear();
  for (const Item& i : items)
    if (i.lag == lag) scratch.push_back(i.base);
  std::sort(scratch.begin(), scratch.end());
  return signs.find_sign(scratch);
}

// At every lag, the tokens are those of a sign.
bool perceivable(const SignTable& signs, const std::vector<Item>& items, std::vector<TokenId>& scratch) {
  for (std::size_t i = 0; i < items.size();) {
    const std::uint32_t lag = items[i].lag;
    if (sign_at_lag(signs, items, lag, scratch) == kNone) return false;
    while (i < items.size() && items[i].lag == lag) ++i;
  }
  return !items.empty();
}

// The items that hold when s1 (`before`) was active for s1 + r1 ->t s2 (`after`) to make
// `target` true, in `pre`; false when the prediction cannot make it true. `history` is set when
// s1's items are among the target's own items of lag t or more, t steps earlier.
bool source_items(const std::vector<Item>& target, const std::vector<Item>& after,
                  const std::vector<Item>& before, std::uint32_t t, std::vector<Item>& pre,
                  bool& history) {
  pre = before;
  for (const Item& y : target) {
    if (std::binary_search(after.begin(), after.end(), y)) continue;
    if (y.lag < t) return false;
    const Item earlier{y.base, y.lag - t};
    if (!std::binary_search(before.begin(), before.end(), earlier)) pre.push_back(earlier);
  }
  std::sort(pre.begin(), pre.end());
  pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
  history = true;
  for (const Item& x : before)
    if (!std::binary_search(target.begin(), target.end(), Item{x.base, x.lag + t})) history = false;
  return true;
}

template <class Groups>
const std::vector<SignId>* group_of(const Groups& groups, const std::vector<Item>& current) {
  const auto it = std::lower_bound(groups.begin(), groups.end(), current,
                                   [](const auto& g, const std::vector<Item>& c) { return g.first < c; });
  return it != groups.end() && it->first == current ? &it->second : nullptr;
}

template <class Groups>
void add_to_group(Groups& groups, const std::vector<Item>& current, SignId node) {
  auto it = std::lower_bound(groups.begin(), groups.end(), current,
                             [](const auto& g, const std::vector<Item>& c) { return g.first < c; });
  if (it == groups.end() || it->first != current) it = groups.insert(it, {current, {}});
  it->second.push_back(node);
}

}  // namespace

void DynamicPolicyMap::regress(const HypothesisStore& store, const std::vector<double>& response_cost,
                               const SignTable& signs) {
  regression_ = true;
  const std::size_t sign_count = signs.size();
  signs_synced_ = sign_count;
  const std::size_t n = store.id_end();
  node_items_.clear();
  node_of_.clear();
  for (SignId s = 0; s < sign_count; ++s) {
    node_items_.push_back(items_of(signs, s));
    node_of_.emplace(node_items_.back(), s);
  }
  signs_by_current_.clear();
  for (SignId s = 0; s < sign_count; ++s) add_to_group(signs_by_current_, current_items(node_items_[s]), s);
  struct Arc {
    SignId to;
    InArc in;
    bool primary;
  };
  std::vector<Arc> arcs;
  for (std::size_t h = 0; h < n; ++h) {
    if (!store.alive(static_cast<HypothesisId>(h))) continue;
    const Hypothesis hyp = store[static_cast<HypothesisId>(h)];
    arcs.push_back(Arc{hyp.s2, InArc{hyp.s1, static_cast<HypothesisId>(h), arc_cost(hyp, response_cost)}, true});
  }
  // Every node's arcs but the hypotheses' own; planning nodes join the end of the list as found.
  std::vector<Item> pre;
  std::vector<TokenId> scratch;
  for (SignId node = 0; node < node_items_.size(); ++node) {
    const std::vector<Item> target = node_items_[node];  // a copy: the list grows below
    if (target.empty() || target[0].lag != 0) continue;  // no current token: no arc is sought
    const std::vector<SignId>* candidates = group_of(signs_by_current_, current_items(target));
    if (candidates == nullptr) continue;
    for (SignId s2 : *candidates) {
      if (s2 == node) continue;  // its hypotheses' own arcs, above
      for (const srse::InArc& by : store.predicting(s2)) {
        const Hypothesis hyp = store[by.id];
        bool history = false;
        if (!source_items(target, node_items_[s2], node_items_[hyp.s1], hyp.delay, pre, history)) continue;
        SignId source = kNone;
        if (const auto it = node_of_.find(pre); it != node_of_.end()) {
          source = it->second;
        } else {
          if (!history || !perceivable(signs, pre, scratch)) continue;
          source = static_cast<SignId>(node_items_.size());
          node_items_.push_back(pre);
          node_of_.emplace(pre, source);
        }
        if (source == node) continue;
        arcs.push_back(Arc{node, InArc{source, by.id, arc_cost(hyp, response_cost)}, false});
      }
    }
  }
  // Planning nodes in the order of their items.
  const std::size_t nodes = node_items_.size();
  std::vector<SignId> order(nodes - sign_count);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<SignId>(sign_count + i);
  std::sort(order.begin(), order.end(), [&](SignId a, SignId b) { return node_items_[a] < node_items_[b]; });
  std::vector<SignId> renumber(nodes);
  for (SignId s = 0; s < sign_count; ++s) renumber[s] = s;
  for (std::size_t i = 0; i < order.size(); ++i) renumber[order[i]] = static_cast<SignId>(sign_count + i);
  {
    std::vector<std::vector<Item>> items(nodes);
    for (SignId v = 0; v < nodes; ++v) items[renumber[v]] = std::move(node_items_[v]);
    node_items_ = std::move(items);
  }
  for (auto& [items, id] : node_of_) id = renumber[id];
  for (Arc& a : arcs) {
    a.to = renumber[a.to];
    a.in.s1 = renumber[a.in.s1];
  }
  planning_sign_.clear();
  planning_by_sign_.assign(sign_count, {});
  nodes_by_current_.clear();
  for (SignId v = 0; v < nodes; ++v) {
    add_to_group(nodes_by_current_, current_items(node_items_[v]), v);
    if (v < sign_count) continue;
    const SignId sign = sign_at_lag(signs, node_items_[v], 0, scratch);
    planning_sign_.push_back(sign);
    planning_by_sign_[sign].push_back(v);
  }
  // The pool: per node its arcs by (hypothesis id, source), each segment with some room.
  std::stable_sort(arcs.begin(), arcs.end(), [](const Arc& a, const Arc& b) {
    return a.to < b.to || (a.to == b.to && (a.in.id < b.in.id || (a.in.id == b.in.id && a.in.s1 < b.in.s1)));
  });
  hot_.assign(nodes, Hot{});
  cold_.assign(nodes, Cold{});
  seg_.assign(nodes, Segment{0, 0, 0});
  std::vector<std::uint32_t> count(nodes, 0);
  for (const Arc& a : arcs) ++count[a.to];
  std::uint32_t begin = 0;
  for (std::size_t s = 0; s < nodes; ++s) {
    seg_[s] = Segment{begin, 0, count[s] + count[s] / 4 + 2};
    begin += seg_[s].capacity;
  }
  pool_.assign(begin, InArc{});
  abandoned_ = 0;
  slot_.assign(n, kNone);
  target_.assign(n, kNone);
  changed_.assign(n, 0);
  extra_.assign(n, {});
  out_.assign(nodes, {});
  for (const Arc& a : arcs) {
    const std::uint32_t slot = append(a.to, a.in);
    if (a.primary) {
      target_[a.in.id] = a.to;
      slot_[a.in.id] = slot;
    } else {
      extra_[a.in.id].push_back(ArcRef{a.to, slot});
    }
    out_[a.in.s1].push_back(ArcRef{a.to, slot});
  }
  synced_ = n;
}

bool DynamicPolicyMap::regress_added(const HypothesisStore& store, const std::vector<double>& response_cost,
                                     const SignTable& signs) {
  const std::size_t n = store.id_end();
  struct Arc {
    SignId to;
    InArc in;
  };
  std::vector<Arc> arcs;
  std::vector<Item> pre;
  for (std::size_t h = synced_; h < n; ++h) {
    if (!store.alive(static_cast<HypothesisId>(h))) continue;
    const Hypothesis hyp = store[static_cast<HypothesisId>(h)];
    const double ce = arc_cost(hyp, response_cost);
    const std::vector<SignId>* targets = group_of(nodes_by_current_, current_items(node_items_[hyp.s2]));
    if (targets == nullptr) return false;  // (s2 is a node of the copy: not reached)
    for (SignId node : *targets) {
      if (node == hyp.s2) continue;
      bool history = false;
      if (!source_items(node_items_[node], node_items_[hyp.s2], node_items_[hyp.s1], hyp.delay, pre, history))
        continue;
      const auto it = node_of_.find(pre);
      if (it == node_of_.end()) {
        std::vector<TokenId> scratch;
        if (history && perceivable(signs, pre, scratch)) return false;  // a new planning node
        continue;
      }
      if (it->second == node) continue;
      arcs.push_back(Arc{node, InArc{it->second, static_cast<HypothesisId>(h), ce}});
    }
  }
  slot_.resize(n, kNone);
  target_.resize(n, kNone);
  changed_.resize(n, 0);
  extra_.resize(n);
  // Each hypothesis's own arc, then its others: new ids are the largest, so every segment stays
  // in (id, source) order.
  std::size_t next = 0;
  for (std::size_t h = synced_; h < n; ++h) {
    if (!store.alive(static_cast<HypothesisId>(h))) continue;
    const Hypothesis hyp = store[static_cast<HypothesisId>(h)];
    target_[h] = hyp.s2;
    slot_[h] = append(hyp.s2, InArc{hyp.s1, static_cast<HypothesisId>(h), arc_cost(hyp, response_cost)});
    out_[hyp.s1].push_back(ArcRef{hyp.s2, slot_[h]});
    for (; next < arcs.size() && arcs[next].in.id == h; ++next) {
      const Arc& a = arcs[next];
      const std::uint32_t slot = append(a.to, a.in);
      extra_[h].push_back(ArcRef{a.to, slot});
      out_[a.in.s1].push_back(ArcRef{a.to, slot});
    }
  }
  synced_ = n;
  return true;
}

}  // namespace srse
