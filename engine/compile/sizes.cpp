#include "engine/compile/sizes.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <string>

namespace blockrun {

namespace {

class SizeInference {
 public:
  SizeInference(FlatDiagram& diagram, const std::vector<int>& loop_cut_sources) : blocks_(diagram.blocks) {
    const int n = static_cast<int>(blocks_.size());
    first_slot_.assign(n + 1, 0);
    for (int b = 0; b < n; ++b) first_slot_[b + 1] = first_slot_[b] + blocks_[b].block->output_count();
    // Each output slot's consumers, one entry per input it feeds (compressed rows).
    std::vector<int> count(first_slot_[n] + 1, 0);
    for (const FlatBlock& f : blocks_)
      for (const auto& [src, port] : f.sources) ++count[slot(src, port) + 1];
    for (std::size_t s = 1; s < count.size(); ++s) count[s] += count[s - 1];
    consumer_start_ = count;
    consumers_.resize(count.back());
    for (int b = 0; b < n; ++b)
      for (const auto& [src, port] : blocks_[b].sources) consumers_[count[slot(src, port)]++] = b;
    // A solved algebraic loop's cut is assumed where its signal comes from, as a UnitDelay's output.
    for (int b = 0; b < n; ++b)
      if (cuts_loops(b) || std::find(loop_cut_sources.begin(), loop_cut_sources.end(), b) != loop_cut_sources.end())
        candidates_.push_back(b);
  }

  void run() {
    for (std::size_t attempt = 0;; ++attempt) {
      const std::optional<Revision> revision = attempt_once();
      if (!revision) return;
      if (attempt > 2 * candidates_.size() + 2)
        throw Error("signal sizes do not settle around a loop", blocks_[revision->block].where(),
                    "give a UnitDelay or DiscreteIntegrator in the loop an 'initial' of the right size");
      guesses_[{revision->block, revision->port}] = revision->size;
    }
  }

 private:
  // An assumed size found wrong: the pass starts again with this one.
  struct Revision {
    int block, port;
    Size size;
  };

  class Context final : public SizeContext {
   public:
    Context(SizeInference& s, int b) : s_(s), b_(b) {}
    Size input(int i) const override {
      const auto [src, port] = s_.blocks_[b_].sources[i];
      if (!s_.known_[s_.slot(src, port)]) throw SizeNotReady{};  // only in an early call, see sizes.hpp
      return s_.blocks_[src].output_sizes[port];
    }
    bool input_known(int i) const override {
      const auto [src, port] = s_.blocks_[b_].sources[i];
      return s_.known_[s_.slot(src, port)];
    }
    void set_output(int i, Size size) override { s_.set_output(b_, i, size); }
    std::string source_of(int i) const override {
      const auto [src, port] = s_.blocks_[b_].sources[i];
      return "'" + s_.blocks_[src].path + "." + s_.blocks_[src].block->output_port(port).name + "'";
    }
    Error input_error(int i, const std::string& message, const std::string& hint = {}) const override {
      Where w = s_.blocks_[b_].where();
      w.port = s_.blocks_[b_].block->input_port(i).name;
      std::string m = message;
      if (m.find("(from ") == std::string::npos) m = "from " + source_of(i) + ": " + m;
      return Error(m, w, hint);
    }
    Error error(const std::string& message, const std::string& hint = {}) const override {
      return Error(message, s_.blocks_[b_].where(), hint);
    }

   private:
    SizeInference& s_;
    int b_;
  };

  int slot(int block, int port) const { return first_slot_[block] + port; }

  static bool has_state(const Block& block) { return block.has_state() || block.has_continuous_state(); }

  // A block that can cut a loop: it has state (discrete or continuous) and none of its inputs
  // feeds through.
  bool cuts_loops(int b) const {
    const Block& block = *blocks_[b].block;
    if (!has_state(block)) return false;
    for (int i = 0; i < block.input_count(); ++i)
      if (block.input_port(i).feedthrough) return false;
    return true;
  }

  void set_output(int b, int o, Size size) {
    FlatBlock& f = blocks_[b];
    if (size.rows < 1 || size.cols < 1)
      throw Error("output '" + f.block->output_port(o).name + "' would be " + size.str(), f.where());
    const int s = slot(b, o);
    if (known_[s]) {
      if (f.output_sizes[o] == size) return;
      if (guessed_[b]) {
        if (!revision_) revision_ = Revision{b, o, size};
        return;
      }
      throw Error("output '" + f.block->output_port(o).name + "' is " + f.output_sizes[o].str() + " and " + size.str() +
                      " at once",
                  f.where());
    }
    f.output_sizes[o] = size;
    known_[s] = 1;
    for (int c = consumer_start_[s]; c < consumer_start_[s + 1]; ++c) {
      const int consumer = consumers_[c];
      if (--unknown_inputs_[consumer] == 0) ready_.push_back(consumer);
    }
  }

  // Asks block b for its sizes. `early`: some inputs are still unknown (a loop-cutting call).
  void ask(int b, bool early) {
    Context context(*this, b);
    try {
      blocks_[b].block->infer_sizes(context);
    } catch (const SizeNotReady&) {
      if (early) return;  // a block that needs its inputs first: it is asked again with them
      throw Error("block asked for an input's size outside its inputs", blocks_[b].where(), "a bug in the block type");
    } catch (const Error&) {
      if (revision_) return;  // the error may come from the wrong assumption
      throw;
    }
    if (early || revision_) return;
    for (int o = 0; o < blocks_[b].block->output_count(); ++o)
      if (!known_[slot(b, o)])
        throw Error("block did not say the size of its output '" + blocks_[b].block->output_port(o).name + "'",
                    blocks_[b].where(), "a bug in the block type");
    done_[b] = 1;
    ++done_count_;
  }

  // One pass over the graph with the current assumptions; a revision when one was wrong.
  std::optional<Revision> attempt_once() {
    const int n = static_cast<int>(blocks_.size());
    known_.assign(first_slot_[n], 0);
    done_.assign(n, 0);
    guessed_.assign(n, 0);
    unknown_inputs_.assign(n, 0);
    ready_.clear();
    done_count_ = 0;
    revision_.reset();
    for (int b = 0; b < n; ++b) {
      unknown_inputs_[b] = blocks_[b].block->input_count();
      if (unknown_inputs_[b] == 0) ready_.push_back(b);
    }
    bool asked_early = false;
    std::size_t next_candidate = 0;
    for (std::size_t head = 0;;) {
      while (head < ready_.size()) {
        const int b = ready_[head++];
        ask(b, false);
        if (revision_) return revision_;
      }
      if (done_count_ == n) return std::nullopt;
      if (!asked_early) {  // once: the waiting blocks with state that know their sizes without their inputs
        asked_early = true;
        for (int b = 0; b < n; ++b)
          if (!done_[b] && unknown_inputs_[b] > 0 && has_state(*blocks_[b].block)) ask(b, true);
        if (head < ready_.size()) continue;
      }
      while (next_candidate < candidates_.size() && !assume(candidates_[next_candidate])) ++next_candidate;
      if (next_candidate == candidates_.size()) refuse_waiting();
    }
  }

  // Assumes the unknown outputs of a waiting loop-cutting block (a scalar, or a revised size);
  // false when it is no use (done, or nothing unknown).
  bool assume(int b) {
    if (done_[b] || guessed_[b]) return false;
    bool any = false;
    for (int o = 0; o < blocks_[b].block->output_count(); ++o) any = any || !known_[slot(b, o)];
    if (!any) return false;
    guessed_[b] = 1;
    for (int o = 0; o < blocks_[b].block->output_count(); ++o) {
      if (known_[slot(b, o)]) continue;
      const auto it = guesses_.find({b, o});
      set_output(b, o, it != guesses_.end() ? it->second : Size{1, 1});
    }
    return true;
  }

  [[noreturn]] void refuse_waiting() const {
    std::vector<std::string> names;
    int first = -1, count = 0;
    for (int b = 0; b < static_cast<int>(blocks_.size()); ++b) {
      if (done_[b]) continue;
      if (first < 0) first = b;
      if (++count <= 10) names.push_back(blocks_[b].path);
    }
    if (count > 10) names.push_back("and " + std::to_string(count - 10) + " more");
    throw Error("cannot work out the signal sizes of: " + join(names) + " (each waits for another's size, around a loop)",
                blocks_[first].where(), "give a UnitDelay or DiscreteIntegrator in the loop an 'initial' of the right size");
  }

  std::vector<FlatBlock>& blocks_;
  std::vector<int> first_slot_;      // block b's outputs are slots first_slot_[b] ..
  std::vector<int> consumer_start_;  // slot s feeds consumers_[consumer_start_[s] .. consumer_start_[s+1])
  std::vector<int> consumers_;
  std::vector<int> candidates_;      // the loop-cutting blocks, in listing order
  std::map<std::pair<int, int>, Size> guesses_;  // (block, output) -> revised assumption

  std::vector<char> known_;          // per slot
  std::vector<char> done_, guessed_;
  std::vector<int> unknown_inputs_;  // per block: inputs whose size is not known yet
  std::vector<int> ready_;           // blocks whose inputs are all known, in the order they became so
  int done_count_ = 0;
  std::optional<Revision> revision_;
};

}  // namespace

void infer_sizes(FlatDiagram& diagram, const std::vector<int>& loop_cut_sources) { SizeInference(diagram, loop_cut_sources).run(); }

}  // namespace blockrun
