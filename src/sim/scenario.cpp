#include "cotrack/sim/scenario.hpp"

namespace cotrack {

const char* law_name(Law law) {
  switch (law) {
    case Law::continuous: return "continuous";
    case Law::sampled: return "sampled";
    case Law::naive_hold: return "naive-hold";
    case Law::kanayama: return "kanayama";
    case Law::kanayama_sampled: return "kanayama-sampled";
  }
  return "?";
}

}  // namespace cotrack
