#include "examples/palpate/figures.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "systems/common/subprocess.h"

namespace palpate {
namespace {

// Whether field(press) never falls from one press to the next (the presses that ran, hard to soft).
template <typename Field>
bool Grows(const std::vector<const PressSummary*>& presses, Field field) {
  for (std::size_t i = 1; i < presses.size(); ++i)
    if (field(*presses[i]) < field(*presses[i - 1])) return false;
  return true;
}

// "two", "five", ... for the counts of an experiment's materials (at most five), digits beyond.
std::string CountWord(std::size_t n) {
  static const char* const kWords[] = {"no", "one", "two", "three", "four", "five"};
  return n < std::size(kWords) ? kWords[n] : fmt::format("{}", n);
}

// What the experiment pressed, for titles: "the seed paper's five materials", or "two of the seed paper's five
// materials".
std::string MaterialsTitle(std::size_t n) {
  return n == 5   ? "the seed paper's five materials"
         : n == 1 ? "one of the seed paper's five materials"
                  : fmt::format("{} of the seed paper's five materials", CountWord(n));
}

}  // namespace

void WriteResultsTable(const std::string& dir, const std::vector<PressSummary>& presses,
                       const std::vector<std::string>& errors) {
  std::ofstream csv(std::filesystem::path(dir) / "results.csv");
  csv << "material,modulus_MPa,tilt_A_deg,tilt_B_deg,offset_x_mm,offset_y_mm,reached_target,time_to_target_s,"
         "normal_force_est_N,normal_force_true_N,lateral_force_true_N,axial_tangential_true_N,facet_tilt_error_deg,"
         "indentation_encoder_mm,indentation_encoder_at_5N_mm,object_indentation_true_mm,pdc_rise_counts,"
         "e17_drop_counts,e7_10_drop_counts,compliance_index,align_paused_s,align_servo_turn_press_deg,"
         "align_servo_turn_hold_deg,"
         "realtime_factor,integrator\n";
  std::ofstream md(std::filesystem::path(dir) / "results.md");
  md << "# palpate experiment: " << MaterialsTitle(presses.size()) << "\n\n"
     << "Every material was pressed to the target force from the same surface pose, which the controller was not "
        "told.\n"
        "Forces at hold (mean of the last second) in the facet frame; indentation from the drive-side encoders.\n\n"
        "| material | E (MPa) | tilt (deg) | reached | t to target (s) | F est (N) | F true (N) | lateral (N) | "
        "tilt err (deg) | indent (mm) | indent at 5 N (mm) | PDC rise | E17 drop | E7-10 drop | index | "
        "paused to align (s) | servo turn press / hold (deg) | RT factor |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<const PressSummary*> ran;  // the presses that ran, hard to soft
  for (std::size_t i = 0; i < presses.size(); ++i) {
    const PressSummary& s = presses[i];
    if (!errors[i].empty()) {
      md << fmt::format("| {} | failed: {} |\n", s.material.empty() ? "?" : s.material, errors[i]);
      continue;
    }
    csv << fmt::format(
        "{},{},{},{},{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.4f},{:.1f},"
        "{:.1f},{:.1f},{:.4f},{:.2f},{:.2f},{:.2f},{:.2f},{}\n",
        s.material, s.modulus_MPa, s.tilt_deg[0], s.tilt_deg[1], s.offset_mm[0], s.offset_mm[1], s.reached_target,
        s.time_to_target_s, s.hold.normal_force_est_N, s.hold.normal_force_true_N, s.hold.lateral_force_true_N,
        s.hold.axial_tangential_true_N, s.hold.facet_tilt_error_deg, s.indentation_encoder_mm,
        s.indentation_encoder_at_5N_mm, s.object_indentation_true_mm, s.pdc_rise_counts, s.e17_drop_counts,
        s.e7_10_drop_counts, s.compliance_index, s.align.paused_s, s.align.servo_turn_press_deg,
        s.align.servo_turn_hold_deg, s.sim.realtime_factor, s.sim.integrator);
    md << fmt::format(
        "| {} | {:.3g} | {:.0f}, {:.0f} | {} | {:.2f} | {:.2f} | {:.2f} | {:+.2f} | {:.2f} | {:.2f} | "
        "{:.2f} | {:.0f} | {:.0f} | {:.0f} | {:.3f} | {:.2f} | {:.1f} / {:.1f} | {:.1f}x |\n",
        s.material, s.modulus_MPa, s.tilt_deg[0], s.tilt_deg[1], s.reached_target ? "yes" : "NO", s.time_to_target_s,
        s.hold.normal_force_est_N, s.hold.normal_force_true_N, s.hold.lateral_force_true_N, s.hold.facet_tilt_error_deg,
        s.indentation_encoder_mm, s.indentation_encoder_at_5N_mm, s.pdc_rise_counts, s.e17_drop_counts,
        s.e7_10_drop_counts, s.compliance_index, s.align.paused_s, s.align.servo_turn_press_deg,
        s.align.servo_turn_hold_deg, s.sim.realtime_factor);
    ran.push_back(&s);
  }
  // The findings compare materials from hard to soft, whatever order they were listed in.
  std::stable_sort(ran.begin(), ran.end(),
                   [](const PressSummary* a, const PressSummary* b) { return a->modulus_MPa > b->modulus_MPa; });
  if (ran.size() < 2) {
    md << fmt::format("\nThe paper's findings compare materials; {} no finding is checked.\n",
                      ran.empty() ? "no press ran, so" : fmt::format("only {} was pressed, so", ran.front()->material));
    return;
  }
  auto yes = [](bool b) { return b ? "yes" : "no"; };
  const bool slower = Grows(ran, [](const PressSummary& s) { return s.time_to_target_s; });
  const bool deeper = Grows(ran, [](const PressSummary& s) { return s.indentation_encoder_at_5N_mm; });
  md << fmt::format("\n## The paper's findings, from the hardest ({}) to the softest ({}) of the {} pressed\n\n",
                    ran.front()->material, ran.back()->material, CountWord(ran.size()));
  md << fmt::format("- softer materials take longer to reach the target: {}\n", yes(slower));
  md << fmt::format("- encoder indentation at 5 N grows toward the soft ones: {}\n", yes(deeper));
  md << fmt::format("- PDC saturates higher on the soft ones: {}\n",
                    yes(Grows(ran, [](const PressSummary& s) { return s.pdc_rise_counts; })));
  md << fmt::format("- E17 drops more on the soft ones: {}\n",
                    yes(Grows(ran, [](const PressSummary& s) { return s.e17_drop_counts; })));
  md << fmt::format("- the compliance index orders {}: {}\n", ran.size() == 2 ? "both" : "all " + CountWord(ran.size()),
                    yes(Grows(ran, [](const PressSummary& s) { return s.compliance_index; })));
  md << "\nThe indentation at 5 N is read off a line fitted to the press's encoder travel against estimated force "
        "between 4 and 6 N. Most of it is the wrist cables' stretch (about 1.35 mm per newton at the facet); the "
        "rubbers themselves indent about 0.4 (neoprene) to 4.5 mm (30 00) at 10 N.\n";
  md << "\nThe paper explains its soft samples' slower rise by the fingertip re-aligning on them. The table's "
        "\"paused to align\" is how long each press's force ramp waited for the facet to align, and \"servo turn\" "
        "how far the orientation servo stepped during the press and during the hold (summary.json's align).\n";
  // The model's explanation, where this run's numbers bear it out: the hardest press paused longer than the softest.
  if (!slower && ran.size() >= 2 && ran.front()->align.paused_s > ran.back()->align.paused_s)
    md << fmt::format(
        "\n\"Softer materials take longer\" is not what this model gives, and not a failed run. Here the time to "
        "target is the force ramp plus the pauses, and the hardest, {}, paused {:.2f} s against {:.2f} s on the "
        "softest, {}: the press waits while an electrode pair is out of balance (align_imbalance), and a tilt "
        "unbalances the facet's electrodes most against a hard surface. On the soft samples both electrodes of a "
        "pair are compressed, so their relative imbalance stays below align_imbalance and the ramp goes on while "
        "the servo turns (README.md, Status).\n",
        ran.front()->material, ran.front()->align.paused_s, ran.back()->align.paused_s, ran.back()->material);
  else if (!slower)
    md << "\n\"Softer materials take longer\" does not show in this run.\n";
  if (!deeper)
    md << "\nThe indentation does not grow monotonically in this run. The hard three differ by only a few tenths "
          "of a millimetre, less than the cables' stretch changes between poses (README.md, Status).\n";
}

std::string GnuplotString(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    out += static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? ' ' : c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string RunGnuplot(const std::string& dir, const std::string& script) {
  try {
    const SubprocessResult r = RunSubprocess({"gnuplot", script}, {"", dir});
    return DescribeFailure("gnuplot", r);
  } catch (const std::exception& e) { return e.what(); }
}

std::string DrawPressFigure(const std::string& dir, const std::string& title) {
  namespace fs = std::filesystem;
  const fs::path script = fs::path(dir) / "press.gp";
  {
    std::ofstream gp(script);
    // Run in dir: the script names trace.csv and press.png relative to it, and the title is quoted.
    gp << "set datafile separator ','\nset key autotitle columnhead\nset grid\nset key outside right\n";
    gp << "set terminal pngcairo size 1000,900 font ',10' noenhanced\nset output 'press.png'\n";
    gp << fmt::format("set multiplot layout 3,1 title {}\n", GnuplotString(title));
    gp << "set xlabel 'time (s)'\nset ylabel 'N'\n";
    gp << "plot 'trace.csv' using 't_s':'F_est_Pz' w l lw 2 title 'normal, estimated', '' using 't_s':'F_normal_true' "
          "w l lw 1 title 'normal, true', '' using 't_s':'F_des_Pz' w l lw 1 dt 2 title 'desired'\n";
    gp << "set ylabel 'mm'\nplot 'trace.csv' using 't_s':'indentation_encoder_mm' w l lw 2 title 'indentation "
          "(encoders)', '' using 't_s':'object_indentation_max_mm' w l lw 1 dt 2 title 'object indentation (true)'\n";
    gp << "set ylabel 'counts'\nplot 'trace.csv' using 't_s':'PDC' w l lw 2 title 'PDC'\n";
    gp << "unset multiplot\n";
  }
  const std::string failed = RunGnuplot(dir, script.filename().string());
  if (!failed.empty()) return failed;
  if (!fs::exists(fs::path(dir) / "press.png")) return "gnuplot ran but wrote no press.png";
  return "";
}

int DrawFigures(const std::string& dir, const std::vector<std::string>& materials) {
  namespace fs = std::filesystem;
  std::string example;  // the press for the single-press figures (5 and 6): the paper's "compliant surface"
  for (const auto& m : materials)
    if (fs::exists(fs::path(dir) / m / "trace.csv")) {
      if (example.empty() || m == "polyurethane_30a") example = m;
    }
  if (example.empty()) return 0;
  const fs::path script = fs::path(dir) / "figures.gp";
  std::ofstream gp(script);
  // Every file the script names is relative to dir (gnuplot runs there), and every text in it is quoted by
  // GnuplotString: neither --out nor a material name can become part of a gnuplot command.
  const auto q = [](const std::string& text) { return GnuplotString(text); };
  const auto trace_of = [&](const std::string& m) { return q((fs::path(m) / "trace.csv").string()); };
  gp << "set datafile separator ','\nset key autotitle columnhead\nset grid\nset key outside right\n";
  gp << "set terminal pngcairo size 1400,900 font ',10' noenhanced\n";
  // One line per material; y2 (optional): a second, dashed line per material in the same colour, titled
  // "<material> <y2_title>".
  auto multi = [&](const std::string& file, const std::string& title, const std::string& y, const std::string& ylabel,
                   const std::string& x = "t_s", const std::string& xlabel = "time (s)", const std::string& y2 = "",
                   const std::string& y2_title = "") {
    gp << fmt::format("set output {}\nset xlabel {}\nset ylabel {}\nset title {}\nplot ", q(file), q(xlabel), q(ylabel),
                      q(title));
    bool first = true;
    int colour = 0;
    for (const auto& m : materials) {
      if (!fs::exists(fs::path(dir) / m / "trace.csv")) continue;
      ++colour;
      gp << (first ? "" : ", ")
         << fmt::format("{} using (column({})):({}) with lines lw 2 lc {} title {}", trace_of(m), q(x), y, colour,
                        q(m));
      if (!y2.empty())
        gp << fmt::format(", {} using (column({})):({}) with lines lw 1 dt 2 lc {} title {}", trace_of(m), q(x), y2,
                          colour, q(m + " " + y2_title));
      first = false;
    }
    gp << "\n";
  };
  const std::string ex = trace_of(example);
  gp << fmt::format(
      "set output 'fig05_electrodes_and_orientation.png'\nset multiplot layout 3,2 title "
      "{}\n",
      q("Figure 5: electrode pairs and orientation corrections (" + example + ")"));
  gp << fmt::format(
      "set xlabel 'time (s)'\nset ylabel 'counts'\nplot {0} using 't_s':'E8' w l title 'E8', {0} "
      "using 't_s':'E9' w l title 'E9'\n",
      ex);
  gp << fmt::format("plot {0} using 't_s':'E7' w l title 'E7', {0} using 't_s':'E10' w l title 'E10'\n", ex);
  gp << fmt::format("plot {0} using 't_s':'E8_minus_E9' w l title 'E8 - E9'\n", ex);
  gp << fmt::format("plot {0} using 't_s':'E7_minus_E10' w l title 'E7 - E10'\n", ex);
  gp << fmt::format("set ylabel 'deg'\nplot {0} using 't_s':'roll_gamma_deg' w l title 'roll correction'\n", ex);
  gp << fmt::format("plot {0} using 't_s':'pitch_beta_deg' w l title 'pitch correction'\nunset multiplot\n", ex);
  gp << fmt::format(
      "set output 'fig06_forces.png'\nset title {}\n"
      "set ylabel 'N'\nplot {} using 't_s':'F_lateral_true' w l lw 2 title 'lateral (x_P), true', "
      "'' using 't_s':'F_axial_true' w l lw 2 title 'axial (x_B), true', "
      "'' using 't_s':'F_normal_true' w l lw 2 title 'normal (z_P), true', "
      "'' using 't_s':'F_est_Pz' w l lw 2 dt 2 title 'normal, estimated'\n",
      q("Figure 6: forces during the press (" + example + ")"), ex);
  // With the press's F_des dashed: its flat steps are the pauses to align the facet (results.md).
  int drawn = 0;  // the presses with a trace, each one line of the multi-material figures
  for (const auto& m : materials) drawn += fs::exists(fs::path(dir) / m / "trace.csv") ? 1 : 0;
  multi("fig07_normal_force.png",
        "Figure 7: normal force from the BioTac, " +
            (drawn == 1 ? example : fmt::format("{} materials", CountWord(static_cast<std::size_t>(drawn)))),
        "column('F_est_Pz')", "estimated normal force (N)", "t_s", "time (s)", "column('F_des_Pz')", "F_des");
  multi("fig08_indentation.png", "Figure 8: indentation from the joint encoders", "column('indentation_encoder_mm')",
        "encoder indentation (mm)");
  multi("fig09_force_vs_indentation.png", "Figure 9: force vs indentation", "column('F_est_Pz')",
        "estimated normal force (N)", "indentation_encoder_mm", "encoder indentation (mm)");
  multi("fig10_pdc.png", "Figure 10: fluid pressure PDC", "column('PDC')", "PDC (counts)");
  multi("fig11_e17.png", "Figure 11: lateral electrode E17", "column('E17')", "E17 (counts)");
  gp.close();
  const std::string failed = RunGnuplot(dir, script.filename().string());
  if (!failed.empty()) {
    fmt::print("palpate: {}; the figures' script is {} (run it in that folder)\n", failed, script.string());
    return 0;
  }
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") ++n;
  return n;
}

}  // namespace palpate
