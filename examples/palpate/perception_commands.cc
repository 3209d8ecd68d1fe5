// `palpate classify`: train the compliance classifier on one sweep's results.csv, test it on another's, report
// accuracy, the confusion matrix and the rank correlation of the compliance index with the true modulus (JSON and
// a PNG drawn by gnuplot).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "examples/palpate/commands.h"
#include "examples/palpate/figures.h"
#include "systems/common/text_parse.h"
#include "systems/perception/compliance_classifier.h"
#include "systems/perception/compliance_evaluation.h"
#include "systems/perception/feature_table.h"
#include "systems/perception/press_features.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;

struct ClassifyOptions {
  std::string train, test, out;
  std::string label = "material";  ///< what the classes are: material, or shape (the object's kind)
  ComplianceClassifierOptions model;
};

// Two panels: the confusion matrix (counts) and the compliance index against the true modulus (log axis).
bool DrawClassifyFigure(const fs::path& out, const ComplianceEvaluation& e, const FeatureTable& test,
                        const std::vector<std::string>& trained) {
  {
    std::ofstream cm(out / "classify_confusion.dat");
    for (std::size_t r = 0; r < e.confusion.size(); ++r)
      for (std::size_t c = 0; c < e.confusion.size(); ++c) cm << c << " " << r << " " << e.confusion[r][c] << "\n";
    std::ofstream ix(out / "classify_index.dat");
    const int col = test.Column("feat_compliance_index");
    for (int i = 0; i < test.size(); ++i) {
      const double v = test.rows[i][col];
      // 1 classified right, 0 wrong, 2 a material the model was not trained on (an intermediate hardness).
      const bool seen = std::find(trained.begin(), trained.end(), test.material[i]) != trained.end();
      const int mark = seen ? (e.predicted[i] == test.material[i] ? 1 : 0) : 2;
      if (std::isfinite(v)) ix << test.modulus_MPa[i] << " " << v << " " << mark << "\n";
    }
  }
  // Gnuplot runs in out: the script names its files relative to it and quotes every text (GnuplotString), so
  // neither the folder's name nor a class name from the CSV can become a gnuplot command.
  const fs::path script = out / "classify.gp";
  std::ofstream gp(script);
  gp << "set terminal pngcairo size 1400,600 font ',10' noenhanced\n";
  gp << "set output 'classify.png'\n";
  gp << "set multiplot layout 1,2\n";
  gp << fmt::format("set title 'confusion matrix: accuracy {:.3f} ({} of {})'\n", e.accuracy, e.correct, e.tested);
  std::string tics;
  for (std::size_t i = 0; i < e.classes.size(); ++i)
    tics += fmt::format("{}{} {}", i ? ", " : "", GnuplotString(e.classes[i]), i);
  gp << fmt::format("set xtics ({}) rotate by 30 right\nset ytics ({})\n", tics, tics);
  // Cells from white (0) to a mid blue (the largest count), each count written in black on the light cells and in
  // white on the dark ones, so the diagonal of a good classifier stays readable.
  int largest = 1;
  for (const auto& row : e.confusion)
    for (int v : row) largest = std::max(largest, v);
  gp << "set xlabel 'predicted'\nset ylabel 'true'\nset yrange [] reverse\n";
  gp << fmt::format("set palette defined (0 '#ffffff', 1 '#2b5c9e')\nset cbrange [0:{}]\n", largest);
  gp << fmt::format(
      "plot 'classify_confusion.dat' using 1:2:3 with image notitle, '' using 1:2:(sprintf('%d',$3)):($3 > {} ? "
      "0xffffff : 0x000000) with labels font ',14' tc rgb variable notitle\n",
      0.5 * largest);
  gp << "unset xtics\nunset ytics\nset xtics\nset ytics\nset yrange [*:*] noreverse\nset logscale x\n";
  gp << fmt::format("set title 'compliance index vs modulus: Spearman rho {:.3f}'\n", e.spearman_index_vs_modulus);
  gp << "set xlabel 'true modulus (MPa)'\nset ylabel 'compliance index (higher = softer)'\n";
  gp << "plot 'classify_index.dat' using 1:($3==1?$2:1/0) with points pt 7 title 'classified right', '' using "
        "1:($3==0?$2:1/0) with points pt 6 title 'classified wrong', '' using 1:($3==2?$2:1/0) with points pt 4 "
        "title 'not trained on'\n";
  gp << "unset multiplot\n";
  gp.close();
  const std::string failed = RunGnuplot(out.string(), script.filename().string());
  if (!failed.empty()) {
    fmt::print(stderr, "palpate classify: {}; the script is {} (run it in that folder)\n", failed, script.string());
    return false;
  }
  return true;
}

int Classify(const ClassifyOptions& o) {
  FeatureTable train = ReadFeatureTable((fs::path(o.train) / "results.csv").string());
  FeatureTable test = ReadFeatureTable((fs::path(o.test) / "results.csv").string());
  if (o.label == "shape") {
    // The same features and model, with the object's kind as the class: does what the robot measures tell a
    // curved object from a flat one, whatever its material? The regression still predicts the modulus.
    for (FeatureTable* t : {&train, &test})
      for (int i = 0; i < t->size(); ++i) t->material[i] = ObjectShape(t->object[i]);
  }
  if (train.size() < 2) {
    throw std::runtime_error(
        fmt::format("{}: {} usable rows (status ok); training needs at least 2", train.source, train.size()));
  }
  // Every measured feature; the table reader never hands over a ground-truth column, and Train refuses any.
  const ComplianceClassifier model =
      ComplianceClassifier::Train(train.columns, train.rows, train.material, train.modulus_MPa, o.model);
  const ComplianceEvaluation e = EvaluateClassifier(model, test);
  const fs::path out = o.out.empty() ? fs::path(o.test) : fs::path(o.out);
  fs::create_directories(out);
  model.Save((out / "classifier.json").string());
  nlohmann::json j = ToJson(e);
  j["label"] = o.label;
  j["train"] = {{"file", train.source}, {"rows", train.size()}};
  j["test"] = {{"file", test.source}, {"rows", test.size()}};
  j["features"] = model.columns();
  j["model"] = (out / "classifier.json").string();
  const bool png = DrawClassifyFigure(out, e, test, model.classes());
  j["figure"] = png ? nlohmann::json((out / "classify.png").string()) : nlohmann::json();
  {
    std::ofstream f(out / "classify.json");
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error(fmt::format("cannot write {}", (out / "classify.json").string()));
  }
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

void RegisterPerceptionCommands(CLI::App& app, CommandRegistry* registry) {
  static ClassifyOptions classify;
  auto* cmd = app.add_subcommand(
      "classify",
      "train the compliance classifier on TRAIN/results.csv, test on TEST/results.csv; report accuracy, "
      "confusion matrix and index-modulus rank correlation as JSON and PNG");
  cmd->add_option("--train", classify.train, "sweep directory with results.csv to train on")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--test", classify.test, "sweep directory with results.csv to test on")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", classify.out,
                  "where classify.json, classify.png and classifier.json go (default: the "
                  "test directory)");
  // Read whole and strictly: "nan", "inf", "-1" and "0.3x" are refused (exit 2), never used.
  cmd->add_option("--ridge", classify.model.ridge,
                  "ridge term of the log-modulus regression (standardized units, "
                  "per row), a number >= 0 (default 0.3)")
      ->check(CLI::Validator(
          [](std::string& text) {
            try {
              ParseDouble(text, "", ValueRange::NonNegative());
              return std::string();
            } catch (const ParseError& e) {
              return std::string(e.what()).substr(2);  // CLI11 puts the option's name before it
            }
          },
          "NUMBER >= 0"));
  cmd->add_option("--label", classify.label,
                  "what the classes are: material (default), or shape, the object's kind (slab, sphere, cylinder, "
                  "lump), to see whether the features tell curvature apart from compliance")
      ->check(CLI::IsMember({"material", "shape"}));
  registry->Add(cmd, [] { return Classify(classify); });
}

}  // namespace palpate
