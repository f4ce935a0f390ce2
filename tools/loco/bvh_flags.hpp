// The BVH reading flags shared by the commands that read clips: --units and --tpose.
#ifndef LOCO_TOOL_BVH_FLAGS_HPP
#define LOCO_TOOL_BVH_FLAGS_HPP

#include "cli.hpp"

#include <loco/io/bvh.hpp>

#include <string>

namespace loco_cli {

// Sets opt.units from --units (default guess) and opt.leading_tpose from --tpose (default `tpose_default`); false
// with `err` naming the flag and its choices for a value it does not know.
inline bool read_bvh_flags(args& a, loco::bvh_read_options& opt, std::string& err,
                           const char* tpose_default = "detect") {
    const std::string units = a.get("--units", "guess");
    if (units == "guess") opt.units = loco::bvh_units::guess;
    else if (units == "m") opt.units = loco::bvh_units::metres;
    else if (units == "cm") opt.units = loco::bvh_units::centimetres;
    else if (units == "mm") opt.units = loco::bvh_units::millimetres;
    else if (units == "in") opt.units = loco::bvh_units::inches;
    else if (units == "cmu") opt.units = loco::bvh_units::cmu;
    else {
        err = "--units must be guess, m, cm, mm, in or cmu";
        return false;
    }
    const std::string tpose = a.get("--tpose", tpose_default);
    if (tpose == "keep") opt.leading_tpose = loco::bvh_tpose::keep;
    else if (tpose == "drop") opt.leading_tpose = loco::bvh_tpose::drop;
    else if (tpose == "detect") opt.leading_tpose = loco::bvh_tpose::detect;
    else {
        err = "--tpose must be detect, keep or drop";
        return false;
    }
    return true;
}

}  // namespace loco_cli

#endif
