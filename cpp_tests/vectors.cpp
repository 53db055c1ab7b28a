#include "vectors.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace gftest {
namespace {

using Tokens = std::vector<std::string>;

/** Reads the file's non-comment lines as token lists. */
class LineReader {
 public:
  explicit LineReader(const std::string& path) : in_(path) {
    if (!in_) {
      throw std::runtime_error("cannot open " + path);
    }
  }

  bool next(Tokens& tokens) {
    std::string line;
    while (std::getline(in_, line)) {
      std::istringstream words(line);
      tokens.assign(std::istream_iterator<std::string>(words), std::istream_iterator<std::string>());
      if (!tokens.empty() && tokens[0][0] != '#') {
        return true;
      }
    }
    return false;
  }

  Tokens expect_line() {
    Tokens tokens;
    if (!next(tokens)) {
      throw std::runtime_error("vectors file ends inside a case");
    }
    return tokens;
  }

 private:
  std::ifstream in_;
};

// strtod, unlike operator>>, reads "inf".
double number(const std::string& token) {
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0') {
    throw std::runtime_error("bad number '" + token + "'");
  }
  return value;
}

std::vector<double> numbers(const Tokens& tokens, std::size_t first, std::size_t count) {
  if (tokens.size() != first + count) {
    throw std::runtime_error("expected " + std::to_string(count) + " numbers after '" + tokens[0] + "'");
  }
  std::vector<double> out;
  for (std::size_t k = first; k < tokens.size(); ++k) {
    out.push_back(number(tokens[k]));
  }
  return out;
}

std::size_t count(const Tokens& tokens) { return static_cast<std::size_t>(std::stoul(tokens.at(1))); }

void read_contacts(LineReader& reader, Vector& v) {
  for (std::size_t i = 0; i < v.num_contacts; ++i) {
    const std::vector<double> x = numbers(reader.expect_line(), 0, 10);
    GfContact c{};
    for (int k = 0; k < 3; ++k) {
      c.position[k] = x[k];
      c.normal[k] = x[3 + k];
      c.tangent[k] = x[6 + k];
    }
    c.friction = x[9];
    v.contacts.push_back(c);
    v.friction.push_back(c.friction);
  }
}

// The file holds G row by row; the API takes it column-major.
void read_grasp_matrix(LineReader& reader, Vector& v) {
  const std::size_t cols = 3 * v.num_contacts;
  v.grasp_matrix.assign(6 * cols, 0.0);
  for (std::size_t r = 0; r < 6; ++r) {
    const std::vector<double> row = numbers(reader.expect_line(), 0, cols);
    for (std::size_t c = 0; c < cols; ++c) {
      v.grasp_matrix[r + 6 * c] = row[c];
    }
  }
  const Tokens friction = reader.expect_line();
  if (friction[0] != "friction") {
    throw std::runtime_error(v.name + ": 'friction' must follow the grasp matrix");
  }
  v.friction = numbers(friction, 1, v.num_contacts);
}

void read_options(const Tokens& t, GfOptions& options) {
  const std::vector<double> x = numbers(t, 1, 3);
  options.friction_model = static_cast<uint32_t>(x[0]);
  options.pyramid_faces = static_cast<uint32_t>(x[1]);
  options.method = static_cast<uint32_t>(x[2]);
}

/** Applies one keyword line to the case; false at "end". */
bool read_field(LineReader& reader, const Tokens& t, Vector& v) {
  const std::string& key = t[0];
  if (key == "contacts") {
    v.num_contacts = count(t);
    read_contacts(reader, v);
  } else if (key == "grasp_matrix") {
    v.num_contacts = count(t);
    read_grasp_matrix(reader, v);
  } else if (key == "options") {
    read_options(t, v.options);
  } else if (key == "normal_limits") {
    const std::vector<double> x = numbers(t, 1, 2);
    v.options.min_normal_force = x[0];
    v.options.max_normal_force = x[1];
  } else if (key == "wrench") {
    const std::vector<double> x = numbers(t, 1, 6);
    std::copy(x.begin(), x.end(), v.wrench.begin());
  } else if (key == "expect") {
    v.feasible = t.at(1) == "feasible";
  } else if (key == "expect_norm") {
    if (t.at(1) != "-") {
      const std::vector<double> x = numbers(t, 1, 2);
      v.norm = std::make_pair(x[0], x[1]);
    }
  } else if (key == "end") {
    return false;
  } else {
    throw std::runtime_error(v.name + ": unknown keyword '" + key + "'");
  }
  return true;
}

}  // namespace

std::vector<Vector> load_vectors(const std::string& path) {
  LineReader reader(path);
  std::vector<Vector> out;
  Tokens t;
  while (reader.next(t)) {
    if (t[0] != "case" || t.size() != 2) {
      throw std::runtime_error("expected 'case <name>', found '" + t[0] + "'");
    }
    Vector v;
    v.name = t[1];
    while (read_field(reader, reader.expect_line(), v)) {
    }
    out.push_back(std::move(v));
  }
  return out;
}

const std::vector<Vector>& shared_vectors() {
  static const std::vector<Vector> vectors = load_vectors(GRASPFORCE_VECTORS);
  return vectors;
}

}  // namespace gftest
