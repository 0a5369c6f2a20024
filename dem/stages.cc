#include "stages.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem
{
  std::string StageSplit::description() const
  {
    const std::string iii =
        noise_limited ? "III not resolved: the COF scatters too much for the band; a moving "
                        "mean of " + std::to_string(window_needed) + " points would resolve it"
                      : "III not reached";
    if (peak_found && steady_found)
      return "I, II, III";
    if (peak_found)
      return "I, II (" + iii + ")";
    if (steady_found)
      return "II, III (no distinct stage I peak)";
    return "II (no distinct stage I peak; " + iii + ")";
  }

  StageSplit detect_stages(const std::vector<double> &s_all, const std::vector<double> &c_all,
                           const StageParameters &prm)
  {
    if (s_all.size() != c_all.size())
      throw std::invalid_argument("detect_stages: distance and COF series differ in length");
    if (!(prm.band > 0.0) || !(prm.min_stage_iii > 0.0 && prm.min_stage_iii < 1.0))
      throw std::invalid_argument("detect_stages: band must be > 0, min_stage_iii in (0, 1)");
    std::vector<double> s, c;
    for (std::size_t i = 0; i < s_all.size(); ++i)
      if (s_all[i] > 0.0)
        s.push_back(s_all[i]), c.push_back(c_all[i]);
    StageSplit out;
    const std::size_t n = s.size();
    if (n < 10)
    {
      // too short to tell: everything is stage II
      out.stage_iii_start = n ? s.back() : 0.0;
      double sum = 0;
      for (const double v : c)
        sum += v;
      out.mean_cof[1] = n ? sum / static_cast<double>(n) : 0.0;
      out.points[1] = n;
      return out;
    }
    const std::size_t w =
        std::min<std::size_t>(prm.window, std::max<std::size_t>(5, n / 10));
    out.window_used = w;
    // centred moving mean over full windows: m[i] for i in [h, n - w + h]
    const std::size_t h = w / 2;
    std::vector<double> prefix(n + 1, 0.0);
    std::vector<double> ps(n + 1, 0.0), pss(n + 1, 0.0), psc(n + 1, 0.0), pcc(n + 1, 0.0);
    for (std::size_t i = 0; i < n; ++i)
    {
      prefix[i + 1] = prefix[i] + c[i];
      ps[i + 1] = ps[i] + s[i];
      pss[i + 1] = pss[i] + s[i] * s[i];
      psc[i + 1] = psc[i] + s[i] * c[i];
      pcc[i + 1] = pcc[i] + c[i] * c[i];
    }
    // mean and standard deviation of c over [j, n)
    auto mean_from = [&](std::size_t j)
    { return (prefix[n] - prefix[j]) / static_cast<double>(n - j); };
    auto sd_from = [&](std::size_t j)
    {
      const double cm = mean_from(j);
      return std::sqrt(std::max(0.0, (pcc[n] - pcc[j]) / static_cast<double>(n - j) - cm * cm));
    };
    // change of the least-squares line through c over [j, n) across that range
    auto fitted_change = [&](std::size_t j)
    {
      const double k = static_cast<double>(n - j);
      const double sm = (ps[n] - ps[j]) / k, cm = (prefix[n] - prefix[j]) / k;
      const double sxx = (pss[n] - pss[j]) / k - sm * sm;
      const double sxc = (psc[n] - psc[j]) / k - sm * cm;
      return sxx > 0.0 ? sxc / sxx * (s[n - 1] - s[j]) : 0.0;
    };
    const std::size_t first = h, last = n - w + h; // inclusive range of full windows
    std::vector<double> m(n, 0.0);
    for (std::size_t i = first; i <= last; ++i)
      m[i] = (prefix[i - h + w] - prefix[i - h]) / static_cast<double>(w);
    // the largest deviation of m from a level over [j, last], from the running max/min
    std::vector<double> mmax(n, -1e300), mmin(n, 1e300);
    for (std::size_t i = last + 1; i-- > first;)
    {
      mmax[i] = std::max(m[i], i < last ? mmax[i + 1] : -1e300);
      mmin[i] = std::min(m[i], i < last ? mmin[i + 1] : 1e300);
    }
    const double span = s.back() - s.front();
    std::size_t j3 = n; // start of stage III (n: not reached)
    for (std::size_t j = first; j <= last; ++j)
    {
      if (s.back() - s[j] < prm.min_stage_iii * span)
        break;
      // the moving mean within the band plus three of its standard errors (sd / sqrt w:
      // the largest of ~n / w independent windows of pure noise reaches ~3 of them);
      // the trend within the band itself (its noise, sd sqrt(12 / (n - j)), is small
      // for a long stage and makes a short one harder to call steady, as it should)
      // (a band narrower than the noise allowance cannot be resolved: such a j is
      // not called steady, and the window that would resolve it is reported)
      const double M = mean_from(j), band = prm.band * std::abs(M);
      const double noise = 3.0 * sd_from(j) / std::sqrt(static_cast<double>(w));
      if (noise > band)
      {
        if (!out.noise_limited)
          out.window_needed = static_cast<std::size_t>(std::ceil(std::pow(noise / band, 2) * w));
        out.noise_limited = true;
        continue;
      }
      const double tol = band + noise;
      if (mmax[j] - M <= tol && M - mmin[j] <= tol && std::abs(fitted_change(j)) <= band)
      {
        j3 = j;
        break;
      }
    }
    out.steady_found = j3 < n;
    // the peak: the largest m before stage III (or in the first half of the run)
    const std::size_t peak_end = out.steady_found ? j3 : std::min(last, n / 2);
    std::size_t jp = first;
    for (std::size_t i = first; i <= peak_end && i <= last; ++i)
      if (m[i] > m[jp])
        jp = i;
    // distinct: above the stationary level by the band plus three standard errors of m
    const double level = out.steady_found ? mean_from(j3) : m[last];
    const double peak_noise = 3.0 * sd_from(0) / std::sqrt(static_cast<double>(w));
    out.peak_found = jp > first && m[jp] - level > prm.band * std::abs(level) + peak_noise;
    const std::size_t j1 = out.peak_found ? jp : 0;
    if (!out.steady_found)
      j3 = n;
    out.stage_i_end = out.peak_found ? s[j1] : 0.0;
    out.stage_iii_start = j3 < n ? s[j3] : s.back();
    const std::size_t bounds[4] = {0, j1, j3, n};
    for (int k = 0; k < 3; ++k)
    {
      const std::size_t a = bounds[k], b = std::max(bounds[k], bounds[k + 1]);
      out.points[k] = b - a;
      out.mean_cof[k] = b > a ? (prefix[b] - prefix[a]) / static_cast<double>(b - a) : 0.0;
    }
    return out;
  }
} // namespace dem
