#include "pocketsphinx_decoder.h"

#include <pocketsphinx.h>
#include <sphinxbase/err.h>

#include <filesystem>
#include <sstream>

#include "facecap/core/error.h"

namespace facecap::lipsync {

namespace {

// Debian's pocketsphinx-en-us, where pkg-config's `modeldir` of pocketsphinx says it is (cmake/FacecapDependencies.cmake).
const std::filesystem::path kModelDir = std::filesystem::path(FACECAP_POCKETSPHINX_MODEL_DIR) / "en-us";
// A word's alternative pronunciations are numbered "word(2)", "word(3)", ...; cmudict stops well before this.
constexpr int kMostPronunciations = 12;

// Its log goes nowhere (no -logfn is given, which would reopen it).
void silence_pocketsphinx_log() {
  static const bool silenced = [] {
    err_set_logfp(nullptr);
    return true;
  }();
  (void)silenced;
}

std::string model_file(const std::string& name) {
  const std::filesystem::path path = kModelDir / name;
  if (!std::filesystem::exists(path))
    throw Error(ErrorKind::file_not_found, path.string(), "pocketsphinx's US English model is missing (install pocketsphinx-en-us: scripts/setup.sh)");
  return path.string();
}

cmd_ln_t* configuration(PocketsphinxDecoder::Search search) {
  const std::string hmm = model_file("en-us"), dict = model_file("cmudict-en-us.dict");
  // Silence frames are kept (no voice-activity cut), so that frame numbers are times in the audio.
  cmd_ln_t* config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict", dict.c_str(), "-remove_silence", "no",
                                 nullptr);
  if (config && search == PocketsphinxDecoder::Search::grammar) {
    // One transcript's grammar leaves little to prune: beams far wider than the word search's cost
    // little (the five LibriVox clips, 25 s of speech, align in about a second either way) and keep
    // the path alive through speech the model matches poorly (espeak-ng's voice lost it at 1e-60).
    for (const char* beam : {"-beam", "-pbeam", "-wbeam"}) cmd_ln_set_float_r(config, beam, 1e-100);
  }
  if (config && search == PocketsphinxDecoder::Search::phone_loop) {
    // CMU's settings for phonetic decoding: a low language-model weight lets the acoustics lead,
    // and beams narrower than the word search's keep the phone loop fast.
    cmd_ln_set_str_r(config, "-allphone", model_file("en-us-phone.lm.bin").c_str());
    cmd_ln_set_float_r(config, "-lw", 2.0);
    cmd_ln_set_float_r(config, "-beam", 1e-20);
    cmd_ln_set_float_r(config, "-pbeam", 1e-20);
  }
  return config;
}

}  // namespace

PocketsphinxDecoder::PocketsphinxDecoder(Search search) {
  silence_pocketsphinx_log();
  config_ = configuration(search);
  decoder_ = config_ ? ps_init(config_) : nullptr;
  if (!decoder_) {
    if (config_) cmd_ln_free_r(config_);
    throw Error(ErrorKind::file_not_found, kModelDir.string(), "pocketsphinx cannot load its model (install pocketsphinx-en-us)");
  }
}

PocketsphinxDecoder::~PocketsphinxDecoder() {
  ps_free(decoder_);
  cmd_ln_free_r(config_);
}

std::vector<std::vector<std::string>> PocketsphinxDecoder::pronunciations(const std::string& word) {
  std::vector<std::vector<std::string>> found;
  for (int variant = 1; variant <= kMostPronunciations; ++variant) {
    const std::string key = variant == 1 ? word : word + "(" + std::to_string(variant) + ")";
    char* phones = ps_lookup_word(decoder_, key.c_str());
    if (!phones) break;
    std::istringstream in(phones);
    ckd_free(phones);
    std::vector<std::string>& pronunciation = found.emplace_back();
    for (std::string phone; in >> phone;) pronunciation.push_back(phone);
  }
  return found;
}

void PocketsphinxDecoder::add_word(const std::string& word, const std::string& phones) {
  if (ps_add_word(decoder_, word.c_str(), phones.c_str(), 0) < 0)
    throw Error(ErrorKind::internal, "pocketsphinx", "refuses the dictionary word '" + word + "' (" + phones + ")");
}

std::optional<std::vector<DecodedSegment>> PocketsphinxDecoder::decode(const std::vector<std::int16_t>& samples,
                                                                        const std::string& jsgf) {
  if (!jsgf.empty() && (ps_set_jsgf_string(decoder_, "transcript", jsgf.c_str()) < 0 || ps_set_search(decoder_, "transcript") < 0))
    throw Error(ErrorKind::internal, "pocketsphinx", "refuses the transcript's grammar");
  if (ps_start_utt(decoder_) < 0 || ps_process_raw(decoder_, samples.data(), samples.size(), FALSE, TRUE) < 0 ||
      ps_end_utt(decoder_) < 0)
    throw Error(ErrorKind::internal, "pocketsphinx", "could not decode the audio");
  int32 score = 0;
  if (!ps_get_hyp(decoder_, &score)) return std::nullopt;
  std::vector<DecodedSegment> segments;
  for (ps_seg_t* seg = ps_seg_iter(decoder_); seg; seg = ps_seg_next(seg)) {
    DecodedSegment& s = segments.emplace_back();
    s.word = ps_seg_word(seg);
    ps_seg_frames(seg, &s.first_frame, &s.last_frame);
  }
  return segments;
}

}  // namespace facecap::lipsync
