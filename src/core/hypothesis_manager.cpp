#include "core/hypothesis_manager.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/sign_table.hpp"

namespace srse {

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

auto mark_of(std::vector<std::pair<HypothesisId, std::uint32_t>>& marks, HypothesisId h) {
  return std::lower_bound(marks.begin(), marks.end(), std::make_pair(h, 0u));
}

}  // namespace

Study* HypothesisManager::begin_study(HypothesisId h, std::uint32_t activations) {
  auto mark = mark_of(study_marks_, h);
  const std::uint32_t last = mark != study_marks_.end() && mark->first == h ? mark->second : 0;
  if (activations < 2 * static_cast<std::uint64_t>(last)) return nullptr;
  auto at = std::lower_bound(studies_.begin(), studies_.end(), h,
                             [](const Study& s, HypothesisId id) { return s.hypothesis < id; });
  return &*studies_.insert(at, Study{h, 0, 0, {}});
}

void HypothesisManager::end_study(HypothesisId h, std::uint32_t activations) {
  auto mark = mark_of(study_marks_, h);
  if (mark != study_marks_.end() && mark->first == h) mark->second = activations;
  else study_marks_.insert(mark, std::make_pair(h, activations));
  std::erase_if(studies_, [h](const Study& s) { return s.hypothesis == h; });
}

void HypothesisManager::discard(HypothesisId h) {
  to_discard_.push_back(h);
  std::erase_if(studies_, [h](const Study& s) { return s.hypothesis == h; });
}

void HypothesisManager::begin_perception() {
  differentiated_now_.clear();
  removed_now_.clear();
}

void HypothesisManager::made_competitor(HypothesisId made) {
  differentiated_now_.push_back(made);
  ++differentiated_count_;
}

void HypothesisManager::forget(std::span<const HypothesisId> gone, bool evicted) {
  const auto is_gone = [&](HypothesisId h) { return std::binary_search(gone.begin(), gone.end(), h); };
  std::erase_if(studies_, [&](const Study& s) { return is_gone(s.hypothesis); });
  std::erase_if(study_marks_, [&](const auto& m) { return is_gone(m.first); });
  std::erase_if(differentiated_now_, is_gone);
  (evicted ? evicted_count_ : discarded_count_) += gone.size();
}

void HypothesisManager::check_loaded(const HypothesisStore& store, const SignTable& signs,
                                     std::size_t responses, std::size_t delays,
                                     std::uint32_t max_lag) const {
  const std::size_t n_hyps = store.id_end();
  const auto live = [&](HypothesisId h) { return store.alive(h); };
  for (HypothesisId h : differentiated_now_)
    if (h >= n_hyps || !live(h)) bad(h >= n_hyps ? "differentiated hypothesis out of range"
                                                 : "differentiated hypothesis is not live");
  for (const Removal& r : removed_now_) {
    if (r.id >= n_hyps || live(r.id)) bad("removed hypothesis is live or out of range");
    const Hypothesis& h = r.hypothesis;
    if (h.s1 >= signs.size() || h.s2 >= signs.size() || h.r1 >= responses)
      bad("removed hypothesis names a sign or response out of range");
  }
  if (active_count_.size() > signs.size()) bad("more activity counts than signs");
  // A list of live hypotheses, ascending ids (`id` reads the id of an entry).
  const auto check_live_ascending = [&](const auto& list, auto id, const char* what) {
    for (std::size_t i = 0; i < list.size(); ++i)
      if (id(list[i]) >= n_hyps || !live(id(list[i])) || (i > 0 && id(list[i]) <= id(list[i - 1])))
        bad(std::string(what) + " out of range or order");
  };
  check_live_ascending(studies_, [](const Study& st) { return st.hypothesis; }, "study of a hypothesis");
  const auto world_token = [&](TokenId t, std::uint32_t lag) {
    return t < signs.token_count() && signs.temporal(t) == nullptr && lag <= max_lag;
  };
  for (const Study& st : studies_) {
    for (const Candidate& c : st.candidates)
      if (!world_token(c.token, c.lag) || (c.token2 != kNone && !world_token(c.token2, c.lag2)) ||
          c.successes > st.successes || c.failures > st.failures)
        bad("study candidate out of range");
  }
  const std::size_t per_response = responses * delays;
  if (!response_taken_.empty() && response_taken_.size() != per_response)
    bad("response statistics of the wrong size");
  if (response_followed_.size() > signs.size() * per_response ||
      (per_response > 0 && response_followed_.size() % per_response != 0))
    bad("response statistics of the wrong size");
  if (chance_base_.size() > n_hyps) bad("more chance bases than hypotheses");
  check_live_ascending(study_marks_, [](const auto& m) { return m.first; }, "study mark");
  check_live_ascending(kept_, [](HypothesisId h) { return h; }, "kept arc");
}

}  // namespace srse
