#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;
using nlohmann::json;

namespace {
std::string temp_path(const std::string& name) {
  return "/tmp/smf_nn_test_" + std::to_string(::getpid()) + "_" + name;
}
std::vector<char> read_bytes(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
void write_bytes(const std::string& p, const std::vector<char>& b) {
  std::ofstream f(p, std::ios::binary);
  f.write(b.data(), std::streamsize(b.size()));
}
// A model built from its config, as a user of load_checkpoint does.
struct Model : Module<float> {
  Linear<float> embed;
  TransformerEncoder<float> encoder;
  explicit Model(const json& cfg, uint64_t seed) : Model(cfg, Rng(seed)) {}
  Model(const json& cfg, Rng rng)
      : Module<float>("Model"),
        embed(LinearOptions(3, cfg.at("dim").get<int64_t>()), rng),
        encoder(TransformerEncoderOptions(TransformerEncoderLayerOptions(cfg.at("dim"), 2, cfg.at("ff")), 1), rng) {
    register_module("embed", embed);
    register_module("encoder", encoder);
  }
  Var<float> forward(const Var<float>& x) const { return encoder(embed(x)); }
};
float train_step(Model& m, Adam<float>& opt, const Tensor<float>& x) {
  auto loss = sum_of_squares(m.forward(Var<float>::constant(x)));
  opt.zero_grad();
  backward(loss);
  opt.step();
  return loss.item();
}
bool same_bits(const Tensor<float>& a, const Tensor<float>& b) {
  return a.shape() == b.shape() && std::memcmp(a.data(), b.data(), a.bytes()) == 0;
}
}  // namespace

TEST_CASE("checkpoint round trip: config, bit-identical outputs, optimizer state continues the run") {
  const json cfg = {{"dim", 8}, {"ff", 16}, {"note", "kinetic codes"}};
  Model a(cfg, 1);
  Adam<float> opt_a(a, AdamOptions().with_lr(1e-2));
  Rng rng(2);
  Tensor<float> x = Tensor<float>::randn({2, 5, 3}, rng);
  for (int i = 0; i < 3; ++i) train_step(a, opt_a, x);
  const std::string path = temp_path("roundtrip.ckpt");
  save_checkpoint(path, a, cfg, &opt_a);
  const Tensor<float> saved = a.embed.weight.value();
  CHECK(access((path + ".tmp." + std::to_string(::getpid())).c_str(), F_OK) != 0);  // renamed away

  const json read_cfg = read_checkpoint_config(path);
  CHECK(read_cfg == cfg);
  Model b(read_cfg, 99);  // different init, overwritten by the load
  Adam<float> opt_b(b);
  CHECK(load_checkpoint(path, b, &opt_b) == cfg);
  CHECK(same_bits(a.forward(Var<float>::constant(x)).value(), b.forward(Var<float>::constant(x)).value()));
  CHECK(opt_b.step_count() == 3);
  CHECK(opt_b.lr() == doctest::Approx(1e-2));
  // One more step on each gives the same parameters: the moments came back exactly.
  CHECK(train_step(a, opt_a, x) == train_step(b, opt_b, x));
  auto pa = a.parameters(), pb = b.parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) CHECK(same_bits(pa[i].value(), pb[i].value()));

  // A double model reads the float file (exact widening).
  auto c = read_checkpoint<double>(path);
  CHECK(c.tensors[0].first == "embed.weight");
  CHECK(c.tensors[0].second[3] == double(saved[3]));
  CHECK(c.optimizer["type"] == "Adam");
  std::remove(path.c_str());
}

TEST_CASE("damaged checkpoints fail with a message naming the offset or the tensor") {
  const json cfg = {{"dim", 4}, {"ff", 8}};
  Model m(cfg, 3);
  const std::string path = temp_path("damaged.ckpt"), bad = temp_path("bad.ckpt");
  save_checkpoint(path, m, cfg);
  const std::vector<char> good = read_bytes(path);
  Model target(cfg, 4);
  auto fails_with = [&](const std::vector<char>& bytes, const std::string& fragment) {
    write_bytes(bad, bytes);
    try {
      load_checkpoint(bad, target);
      FAIL("no error for a file that should give: " << fragment);
    } catch (const CheckpointError& e) {
      CHECK_MESSAGE(std::string(e.what()).find(fragment) != std::string::npos, std::string(e.what()));
    }
  };

  SUBCASE("truncated") {
    fails_with({good.begin(), good.begin() + 10}, "truncated at byte offset 8 reading the format version");
    fails_with({good.begin(), good.end() - 2}, "truncated at byte offset");
    // Cut inside the first tensor's data: the message names it.
    fails_with({good.begin(), good.begin() + 140}, "tensor 'embed.weight'");
  }
  SUBCASE("corrupted data") {
    std::vector<char> b = good;
    b[good.size() - 12] ^= 0x10;  // inside the last tensor's data (before its CRC and the trailer)
    fails_with(b, "checksum mismatch for tensor 'encoder.norm.bias'");
    b = good;
    b[30] ^= 0x01;  // inside the config JSON
    fails_with(b, "checksum mismatch for the header");
  }
  SUBCASE("wrong version and magic") {
    std::vector<char> b = good;
    b[8] = 7;
    fails_with(b, "format version 7 at byte offset 8 is not supported (this build reads version 1)");
    b = good;
    b[0] = 'X';
    fails_with(b, "not an smf checkpoint");
  }
  SUBCASE("wrong shape, missing and extra tensors") {
    Model wider(json{{"dim", 6}, {"ff", 8}}, 5);
    CHECK_THROWS_WITH_AS(load_checkpoint(path, wider), doctest::Contains("tensor 'embed.weight' has shape [4, 3] in the file, the model expects [6, 3]"),
                         CheckpointError);
    Linear<float> lin(LinearOptions(3, 4), *std::make_unique<Rng>(1));
    CHECK_THROWS_WITH_AS(load_checkpoint(path, lin), doctest::Contains("tensor 'weight' is missing"), CheckpointError);
    Checkpoint<float> small;
    small.tensors = {{"weight", lin.weight.value()}, {"bias", lin.bias.value()}, {"extra", Tensor<float>({2})}};
    write_checkpoint(bad, small);
    CHECK_THROWS_WITH_AS(load_checkpoint(bad, lin), doctest::Contains("tensor 'extra' is not in the model"), CheckpointError);
    Adam<float> opt(lin);
    small.tensors.pop_back();
    write_checkpoint(bad, small);
    CHECK_THROWS_WITH_AS(load_checkpoint(bad, lin, &opt), doctest::Contains("holds no optimizer state"), CheckpointError);
  }
  SUBCASE("a failed load leaves the model unchanged") {
    std::vector<char> b = good;
    b[good.size() - 30] ^= 0x10;
    write_bytes(bad, b);
    const Tensor<float> before = target.embed.weight.value();
    CHECK_THROWS_AS(load_checkpoint(bad, target), CheckpointError);
    CHECK(same_bits(before, target.embed.weight.value()));
  }
  SUBCASE("every truncation and every flipped byte is caught, never a crash") {
    Linear<float> lin(LinearOptions(2, 2), *std::make_unique<Rng>(1));
    save_checkpoint(path, lin, json{{"k", 1}});
    const std::vector<char> small = read_bytes(path);
    int caught = 0;
    for (std::size_t n = 0; n < small.size(); ++n) {
      write_bytes(bad, {small.begin(), small.begin() + n});
      CHECK_THROWS_AS(read_checkpoint<float>(bad), CheckpointError);
      ++caught;
    }
    for (std::size_t i = 0; i < small.size(); ++i) {
      std::vector<char> b = small;
      b[i] ^= 0x5A;
      write_bytes(bad, b);
      CHECK_THROWS_AS(read_checkpoint<float>(bad), CheckpointError);
      ++caught;
    }
    CHECK(caught == int(2 * small.size()));
    std::vector<char> extra = small;
    extra.push_back(0);
    write_bytes(bad, extra);
    CHECK_THROWS_WITH_AS(read_checkpoint<float>(bad), doctest::Contains("unexpected bytes after the trailer"), CheckpointError);
  }
  CHECK_THROWS_WITH_AS(read_checkpoint<float>(temp_path("nonexistent")), doctest::Contains("cannot open"), CheckpointError);
  std::remove(path.c_str());
  std::remove(bad.c_str());
}

TEST_CASE("a checkpoint writer killed (SIGKILL) at any moment leaves a whole checkpoint: the old one or the new one") {
  const json cfg = {{"dim", 128}, {"ff", 512}};  // ~0.8 MB of tensors: a write takes some milliseconds
  Model a(cfg, 5), b(cfg, 6);
  const std::string path = temp_path("killed.ckpt");
  save_checkpoint(path, a, json{{"generation", 0}});
  int newer = 0;
  for (int delay_us : {0, 300, 1000, 3000, 8000, 20000, 100000, 500000}) {
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {  // overwrite the checkpoint again and again until killed
      try {
        for (int g = 1;; ++g) save_checkpoint(path, g % 2 ? b : a, json{{"generation", g}});
      } catch (...) {
        ::_exit(3);
      }
    }
    ::usleep(useconds_t(delay_us));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    CHECK(WIFSIGNALED(status));
    std::remove((path + ".tmp." + std::to_string(child)).c_str());  // what the killed writer left
    Checkpoint<float> c;
    REQUIRE_NOTHROW(c = read_checkpoint<float>(path));  // whole: every length and CRC checks out
    const int g = c.config.at("generation").get<int>();
    newer += g > 0;
    const Model& want = g % 2 ? b : a;
    const auto params = want.named_parameters();
    REQUIRE(c.tensors.size() == params.size());
    for (std::size_t i = 0; i < params.size(); ++i) CHECK(same_bits(c.tensors[i].second, params[i].second.value()));
  }
  CHECK(newer > 0);  // the writer did replace the file before some kill
  std::remove(path.c_str());
}
