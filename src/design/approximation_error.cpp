#include "fzlmi/design/approximation_error.hpp"

#include "fzlmi/core/error.hpp"
#include "fzlmi/core/word_list.hpp"

namespace fzlmi::design {

const char* ToString(ApproximationSource s) {
  switch (s) {
    case ApproximationSource::kGiven: return "given";
    case ApproximationSource::kFitted: return "fitted";
    case ApproximationSource::kSpecGrid: return "spec_grid";
    case ApproximationSource::kNotRecorded: return "not_recorded";
  }
  return "?";
}

ApproximationSource ParseApproximationSource(const std::string& text, const std::string& what) {
  for (ApproximationSource s : {ApproximationSource::kGiven, ApproximationSource::kFitted, ApproximationSource::kSpecGrid,
                                ApproximationSource::kNotRecorded})
    if (text == ToString(s)) return s;
  throw InputError(what + ": " + fzlmi::internal::ExpectedWords({"given", "fitted", "spec_grid", "not_recorded"}, text));
}

}  // namespace fzlmi::design
