#include "ftalloc/reference/lmi_design.h"

#include <fcntl.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cstdio>
#include <cstdlib>
#include <map>

extern "C" {
#include <csdp/declarations.h>
}

namespace ftalloc::reference {
namespace {

// The SDP in CSDP's dual form: find y minimising aᵀy with Σ_k y_k F_k − C ⪰ 0, block diagonal.
// Each F_k is kept as dense symmetric blocks here and handed to CSDP as sparse upper triangles.
struct SdpBuilder {
  std::vector<int> block_sizes;
  Eigen::VectorXd objective;                        // a
  std::vector<Eigen::MatrixXd> constant;            // C, per block
  std::vector<std::map<int, Eigen::MatrixXd>> F;    // F[k][block]

  explicit SdpBuilder(int variables) : objective(Eigen::VectorXd::Zero(variables)), F(variables) {}
  int AddBlock(int size) {
    block_sizes.push_back(size);
    constant.push_back(Eigen::MatrixXd::Zero(size, size));
    return static_cast<int>(block_sizes.size()) - 1;
  }
  Eigen::MatrixXd& Coefficient(int variable, int block) {
    auto& m = F[variable][block];
    if (m.size() == 0) m = Eigen::MatrixXd::Zero(block_sizes[block], block_sizes[block]);
    return m;
  }
};

// Runs CSDP's easy_sdp on the builder's problem; y receives the dual solution.
int SolveWithCsdp(const SdpBuilder& sdp, Eigen::VectorXd* y) {
  const int blocks = static_cast<int>(sdp.block_sizes.size());
  const int k = static_cast<int>(sdp.F.size());
  int n = 0;
  for (int s : sdp.block_sizes) n += s;
  struct blockmatrix C;
  C.nblocks = blocks;
  C.blocks = static_cast<blockrec*>(calloc(blocks + 1, sizeof(blockrec)));
  for (int b = 0; b < blocks; ++b) {
    const int s = sdp.block_sizes[b];
    blockrec& r = C.blocks[b + 1];
    r.blockcategory = MATRIX;
    r.blocksize = s;
    r.data.mat = static_cast<double*>(calloc(static_cast<std::size_t>(s * s), sizeof(double)));
    for (int i = 1; i <= s; ++i) {
      for (int j = 1; j <= s; ++j) r.data.mat[ijtok(i, j, s)] = sdp.constant[b](i - 1, j - 1);
    }
  }
  double* a = static_cast<double*>(calloc(k + 1, sizeof(double)));
  for (int v = 0; v < k; ++v) a[v + 1] = sdp.objective[v];
  auto* constraints = static_cast<constraintmatrix*>(calloc(k + 1, sizeof(constraintmatrix)));
  for (int v = 0; v < k; ++v) {
    constraints[v + 1].blocks = nullptr;
    // Prepend from the highest block down, so that the list runs in increasing block order.
    for (auto it = sdp.F[v].rbegin(); it != sdp.F[v].rend(); ++it) {
      const int b = it->first;
      const Eigen::MatrixXd& m = it->second;
      std::vector<std::tuple<int, int, double>> entries;
      for (int j = 0; j < m.cols(); ++j) {
        for (int i = 0; i <= j; ++i) {
          if (m(i, j) != 0.0) entries.emplace_back(i + 1, j + 1, m(i, j));
        }
      }
      if (entries.empty()) continue;
      auto* block = static_cast<sparseblock*>(calloc(1, sizeof(sparseblock)));
      const std::size_t count = entries.size();
      block->blocknum = b + 1;
      block->blocksize = sdp.block_sizes[b];
      block->constraintnum = v + 1;
      block->numentries = static_cast<int>(count);
      block->issparse = 1;
      block->entries = static_cast<double*>(calloc(count + 1, sizeof(double)));
      block->iindices = static_cast<int*>(calloc(count + 1, sizeof(int)));
      block->jindices = static_cast<int*>(calloc(count + 1, sizeof(int)));
      for (std::size_t e = 0; e < count; ++e) {
        block->iindices[e + 1] = std::get<0>(entries[e]);
        block->jindices[e + 1] = std::get<1>(entries[e]);
        block->entries[e + 1] = std::get<2>(entries[e]);
      }
      block->next = constraints[v + 1].blocks;
      constraints[v + 1].blocks = block;
    }
  }
  struct blockmatrix X, Z;
  double* dual = nullptr;
  double pobj = 0, dobj = 0;
  // CSDP prints its iterations on standard output; keep ftalloc's output clean.
  std::fflush(stdout);
  const int saved_stdout = dup(STDOUT_FILENO);
  const int null_fd = open("/dev/null", O_WRONLY);
  if (null_fd >= 0) dup2(null_fd, STDOUT_FILENO);
  initsoln(n, k, C, a, constraints, &X, &dual, &Z);
  const int code = easy_sdp(n, k, C, a, constraints, 0.0, &X, &dual, &Z, &pobj, &dobj);
  std::fflush(stdout);
  if (saved_stdout >= 0) {
    dup2(saved_stdout, STDOUT_FILENO);
    close(saved_stdout);
  }
  if (null_fd >= 0) close(null_fd);
  y->resize(k);
  for (int v = 0; v < k; ++v) (*y)[v] = dual[v + 1];
  free_prob(n, k, C, a, constraints, X, dual, Z);
  return code;
}

const char* CsdpMessage(int code) {
  switch (code) {
    case 0: return "solved";
    case 1: return "CSDP: primal infeasible (the LMIs are feasible only if the dual is)";
    case 2: return "CSDP: dual infeasible — the LMIs have no solution";
    case 3: return "CSDP: partial success (solution near optimal, not to full accuracy)";
    case 4: return "CSDP: maximum iterations reached";
    case 5: return "CSDP: stuck at the edge of primal feasibility";
    case 6: return "CSDP: stuck at the edge of dual feasibility";
    case 7: return "CSDP: lack of progress";
    case 8: return "CSDP: X, Z or O singular";
    case 9: return "CSDP: NaN or Inf detected";
    default: return "CSDP: unknown return code";
  }
}

double MaxEigenvalue(const Eigen::MatrixXd& symmetric) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(0.5 * (symmetric + symmetric.transpose()),
                                                        Eigen::EigenvaluesOnly);
  return solver.eigenvalues().maxCoeff();
}

}  // namespace

bool DesignPdcGains(const std::vector<LocalModel>& models, const PdcLmiOptions& options,
                    PdcCertificate* c, std::string* error) {
  if (models.empty()) return *error = "no local models", false;
  const int n = static_cast<int>(models[0].A.rows()), p = static_cast<int>(models[0].B.cols());
  for (const LocalModel& m : models) {
    if (m.A.rows() != n || m.A.cols() != n || m.B.rows() != n || m.B.cols() != p) {
      return *error = "local models: every A must be n×n and every B n×p with the same n and p", false;
    }
  }
  if (!(options.decay_rate >= 0) || !(options.definiteness_margin > 0) || !(options.x_max > 0)) {
    return *error = "LMI options: decay_rate ≥ 0, definiteness_margin > 0, x_max > 0", false;
  }
  const int rules = static_cast<int>(models.size());
  // Variables: X (upper triangle, n(n+1)/2), M_i (p×n each, column-major), κ.
  const int x_count = n * (n + 1) / 2, m_count = p * n;
  const int variables = x_count + rules * m_count + 1;
  const int kappa = variables - 1;
  auto x_index = [&](int i, int j) {  // i ≤ j
    return j * (j + 1) / 2 + i;
  };
  auto x_basis = [&](int v) {  // E_ij + E_ji (or E_ii)
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i <= j; ++i) {
        if (x_index(i, j) == v) E(i, j) = E(j, i) = 1.0;
      }
    }
    return E;
  };
  auto m_index = [&](int rule, int r, int col) { return x_count + rule * m_count + col * p + r; };
  SdpBuilder sdp(variables);
  sdp.objective[kappa] = 1.0;
  const double delta = options.definiteness_margin, alpha = options.decay_rate;

  const int lower_block = sdp.AddBlock(n);  // X − εI ⪰ 0
  const int upper_block = sdp.AddBlock(n);  // x_max I − X ⪰ 0
  sdp.constant[lower_block] = delta * Eigen::MatrixXd::Identity(n, n);
  sdp.constant[upper_block] = -options.x_max * Eigen::MatrixXd::Identity(n, n);
  for (int v = 0; v < x_count; ++v) {
    sdp.Coefficient(v, lower_block) = x_basis(v);
    sdp.Coefficient(v, upper_block) = -x_basis(v);
  }
  // −Q − δI ⪰ 0 for each Q of eqs. 16–17; Q = Σ_i (A_i X + X A_iᵀ + 2αX) − Σ (B_i M_j + (·)ᵀ).
  c->lmi_pairs.clear();
  for (int i = 0; i < rules; ++i) c->lmi_pairs.emplace_back(i, i);
  for (int i = 0; i < rules; ++i) {
    for (int j = i + 1; j < rules; ++j) c->lmi_pairs.emplace_back(i, j);
  }
  for (const auto& [i, j] : c->lmi_pairs) {
    const int block = sdp.AddBlock(n);
    sdp.constant[block] = delta * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd A_sum = i == j ? models[i].A : Eigen::MatrixXd(models[i].A + models[j].A);
    const double decay = i == j ? 2.0 * alpha : 4.0 * alpha;
    for (int v = 0; v < x_count; ++v) {
      const Eigen::MatrixXd E = x_basis(v);
      sdp.Coefficient(v, block) = -(A_sum * E + E * A_sum.transpose() + decay * E);
    }
    // (B_a M_b) terms: (a, b) = (i, i) or (i, j) and (j, i).
    std::vector<std::pair<int, int>> terms = i == j ? std::vector<std::pair<int, int>>{{i, i}}
                                                    : std::vector<std::pair<int, int>>{{i, j}, {j, i}};
    for (const auto& [a, b] : terms) {
      for (int col = 0; col < n; ++col) {
        for (int r = 0; r < p; ++r) {
          Eigen::MatrixXd E = Eigen::MatrixXd::Zero(p, n);
          E(r, col) = 1.0;
          const Eigen::MatrixXd BE = models[a].B * E;  // B_a · (unit entry of M_b)
          sdp.Coefficient(m_index(b, r, col), block) += BE + BE.transpose();
        }
      }
    }
  }
  // Gain bounds [κI Mᵀ; M I] ⪰ 0.
  for (int rule = 0; rule < rules; ++rule) {
    const int block = sdp.AddBlock(n + p);
    sdp.constant[block].bottomRightCorner(p, p) = -Eigen::MatrixXd::Identity(p, p);
    sdp.Coefficient(kappa, block).topLeftCorner(n, n) = Eigen::MatrixXd::Identity(n, n);
    for (int col = 0; col < n; ++col) {
      for (int r = 0; r < p; ++r) {
        Eigen::MatrixXd& F = sdp.Coefficient(m_index(rule, r, col), block);
        F(n + r, col) = F(col, n + r) = 1.0;
      }
    }
  }

  Eigen::VectorXd y;
  c->solver_code = SolveWithCsdp(sdp, &y);
  c->message = CsdpMessage(c->solver_code);
  c->decay_rate = alpha;
  c->gain_bound = y[kappa];
  c->X = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) c->X(i, j) = c->X(j, i) = y[x_index(i, j)];
  }
  std::vector<Eigen::MatrixXd> M(static_cast<std::size_t>(rules), Eigen::MatrixXd::Zero(p, n));
  for (int rule = 0; rule < rules; ++rule) {
    for (int col = 0; col < n; ++col) {
      for (int r = 0; r < p; ++r) M[rule](r, col) = y[m_index(rule, r, col)];
    }
  }
  // The X-form margins, as the solver was asked to satisfy them.
  c->lmi_max_eigenvalues.clear();
  for (const auto& [i, j] : c->lmi_pairs) {
    Eigen::MatrixXd Q;
    if (i == j) {
      const Eigen::MatrixXd BM = models[i].B * M[i];
      Q = models[i].A * c->X + c->X * models[i].A.transpose() - BM - BM.transpose() + 2 * alpha * c->X;
    } else {
      const Eigen::MatrixXd A_sum = models[i].A + models[j].A;
      const Eigen::MatrixXd BM = models[i].B * M[j] + models[j].B * M[i];
      Q = A_sum * c->X + c->X * A_sum.transpose() - BM - BM.transpose() + 4 * alpha * c->X;
    }
    c->lmi_max_eigenvalues.push_back(MaxEigenvalue(Q));
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> x_eig(c->X, Eigen::EigenvaluesOnly);
  if (x_eig.eigenvalues().minCoeff() <= 0) {
    c->feasible = false;
    c->message += "; the returned X is not positive definite";
    return true;
  }
  c->P = c->X.inverse();
  c->gains.clear();
  for (int rule = 0; rule < rules; ++rule) c->gains.push_back(M[rule] * c->P);
  c->feasible = VerifyPdcCertificate(models, c);
  if (!c->feasible) c->message += "; the P-form check of eqs. 16–17 failed: no certificate";
  return true;
}

bool VerifyPdcCertificate(const std::vector<LocalModel>& models, PdcCertificate* c, double tolerance) {
  const int rules = static_cast<int>(models.size());
  if (c->P.size() == 0 || static_cast<int>(c->gains.size()) != rules) return false;
  const Eigen::MatrixXd& P = c->P;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> p_eig(0.5 * (P + P.transpose()), Eigen::EigenvaluesOnly);
  c->min_eigenvalue_P = p_eig.eigenvalues().minCoeff();
  c->max_eigenvalue_P = p_eig.eigenvalues().maxCoeff();
  bool ok = c->min_eigenvalue_P > 0;
  const double alpha = c->decay_rate, scale = c->max_eigenvalue_P;
  auto G = [&](int i, int j) -> Eigen::MatrixXd { return models[i].A - models[i].B * c->gains[j]; };
  c->verified_max_eigenvalues.clear();
  c->closed_loop_eigenvalues.clear();
  for (int i = 0; i < rules; ++i) {
    const Eigen::MatrixXd g = G(i, i);
    const double e = MaxEigenvalue(g.transpose() * P + P * g + 2 * alpha * P);
    c->verified_max_eigenvalues.push_back(e);
    ok &= e <= -tolerance * scale;
    Eigen::EigenSolver<Eigen::MatrixXd> closed(g, false);
    std::vector<std::complex<double>> values;
    for (int k = 0; k < closed.eigenvalues().size(); ++k) values.push_back(closed.eigenvalues()[k]);
    c->closed_loop_eigenvalues.push_back(std::move(values));
  }
  for (int i = 0; i < rules; ++i) {
    for (int j = i + 1; j < rules; ++j) {
      const Eigen::MatrixXd g = G(i, j) + G(j, i);  // eq. 17, symmetrised pair
      const double e = MaxEigenvalue(g.transpose() * P + P * g + 4 * alpha * P);
      c->verified_max_eigenvalues.push_back(e);
      ok &= e <= -tolerance * scale;
    }
  }
  return ok;
}

nlohmann::json ToJson(const PdcCertificate& c) {
  auto matrix = [](const Eigen::MatrixXd& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < m.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (int j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
      rows.push_back(row);
    }
    return rows;
  };
  nlohmann::json gains = nlohmann::json::array(), eigen = nlohmann::json::array(), pairs = nlohmann::json::array();
  for (const auto& K : c.gains) gains.push_back(matrix(K));
  for (const auto& values : c.closed_loop_eigenvalues) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& v : values) list.push_back({v.real(), v.imag()});
    eigen.push_back(list);
  }
  for (std::size_t k = 0; k < c.lmi_pairs.size(); ++k) {
    pairs.push_back({{"i", c.lmi_pairs[k].first}, {"j", c.lmi_pairs[k].second},
                     {"max_eigenvalue_Q_X_form", c.lmi_max_eigenvalues[k]},
                     {"max_eigenvalue_P_form", k < c.verified_max_eigenvalues.size()
                                                   ? nlohmann::json(c.verified_max_eigenvalues[k])
                                                   : nlohmann::json(nullptr)}});
  }
  return {{"feasible", c.feasible}, {"solver", "CSDP (libsdp-dev), easy_sdp"}, {"solver_code", c.solver_code},
          {"message", c.message}, {"decay_rate_per_s", c.decay_rate}, {"gain_bound_kappa", c.gain_bound},
          {"P", matrix(c.P)}, {"P_eigenvalue_range", {c.min_eigenvalue_P, c.max_eigenvalue_P}},
          {"gains_K", gains}, {"lmi_margins", pairs},
          {"closed_loop_eigenvalues_per_rule", eigen}};
}

}  // namespace ftalloc::reference
