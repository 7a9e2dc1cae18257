// SPDX-License-Identifier: Apache-2.0
// The hair BSDF of Chiang, Bitterli, Tappan and Burley 2016 ("A Practical and Controllable Hair
// and Fur Model for Production Path Tracing", EGSR), in the form of pbrt-v3's HairBSDF
// (Pharr, Jakob, Humphreys, "Physically Based Rendering" 3rd ed., section 9.9 / pbrt-v4's
// HairBxDF). Where each piece comes from:
// - lobes p = 0 (R), 1 (TT), 2 (TRT) and a residual p = 3 for all higher orders: Marschner et
//   al. 2003's decomposition, the residual as in Chiang et al. section 4;
// - longitudinal M_p: d'Eon et al. 2011 (eq. 7 there), a von Mises-Fisher-like lobe with the
//   modified Bessel I0; for v <= 0.1 evaluated through log I0 (pbrt-v3 eq. 9.50 and its
//   "LogI0" asymptotic form) to avoid overflow;
// - variance v from the longitudinal roughness beta_m: Chiang et al. eq. 7
//   (v = (0.726 b + 0.812 b^2 + 3.7 b^20)^2), with v_TT = v/4 and v_TRT = 4 v (Marschner);
// - azimuthal logistic scale s from beta_n: Chiang et al. eq. 8
//   (s = sqrt(pi/8) (0.265 b + 1.194 b^2 + 5.372 b^22));
// - attenuation A_p: Fresnel of a dielectric at cos(theta_o) cos(gamma_o), absorption
//   T = exp(-sigma_a 2 cos(gamma_t) / cos(theta_t)) with the modified index
//   eta' = sqrt(eta^2 - sin^2 theta_o) / cos theta_o (Bravais), A_0 = f, A_1 = (1-f)^2 T,
//   A_p = A_{p-1} T f, and the geometric series for the residual (pbrt-v3 eq. 9.47-9.49);
// - N_p: a logistic over the azimuth trimmed to [-pi, pi] around
//   Phi(p) = 2 p gamma_t - 2 gamma_o + p pi (Chiang et al. section 4.2);
// - scale tilt alpha: the lobes shifted by -2 alpha (R), alpha (TT), 4 alpha (TRT), applied by
//   rotating theta_o with sin/cos of 2^k alpha (pbrt-v3 section 9.9.4);
// - sigma_a from melanin: eumelanin (0.419, 0.697, 1.37) and pheomelanin (0.187, 0.4, 1.05)
//   per unit concentration (d'Eon et al. 2011, as pbrt-v3's SigmaAFromConcentration);
//   from a colour: Chiang et al. eq. 9.
#include <hairmesh/render.hpp>

#include <glm/common.hpp>
#include <glm/exponential.hpp>

#include <algorithm>
#include <cmath>

namespace hairmesh {

namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr int kPMax = 3;
constexpr float kSqrtPiOver8 = 0.626657069f;

inline float sqr(float x) { return x * x; }
inline float safeSqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
inline float safeAsin(float x) { return std::asin(std::clamp(x, -1.0f, 1.0f)); }

inline float luminance(const Rgb& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// Modified Bessel function of the first kind, order 0: its power series (10 terms).
float besselI0(float x)
{
    float val = 0.0f, x2i = 1.0f;
    double ifact = 1.0;
    float i4 = 1.0f;
    for (int i = 0; i < 10; ++i) {
        if (i > 1) ifact *= i;
        val += float(double(x2i) / (double(i4) * ifact * ifact));
        x2i *= x * x;
        i4 *= 4.0f;
    }
    return val;
}

// log I0(x): its asymptotic expansion above 12 (no overflow for sharp lobes).
float logBesselI0(float x)
{
    if (x > 12.0f)
        return x + 0.5f * (-std::log(2.0f * kPi) + std::log(1.0f / x) + 1.0f / (8.0f * x));
    return std::log(besselI0(x));
}

// Unpolarised Fresnel reflectance of a dielectric interface (outside index 1, inside eta).
float fresnelDielectric(float cosThetaI, float eta)
{
    cosThetaI = std::clamp(cosThetaI, -1.0f, 1.0f);
    if (cosThetaI < 0.0f) {
        eta = 1.0f / eta;
        cosThetaI = -cosThetaI;
    }
    float sin2ThetaI = 1.0f - sqr(cosThetaI);
    float sin2ThetaT = sin2ThetaI / sqr(eta);
    if (sin2ThetaT >= 1.0f) return 1.0f;
    float cosThetaT = safeSqrt(1.0f - sin2ThetaT);
    float rParl = (eta * cosThetaI - cosThetaT) / (eta * cosThetaI + cosThetaT);
    float rPerp = (cosThetaI - eta * cosThetaT) / (cosThetaI + eta * cosThetaT);
    return 0.5f * (sqr(rParl) + sqr(rPerp));
}

float logistic(float x, float s)
{
    x = std::abs(x);
    return std::exp(-x / s) / (s * sqr(1.0f + std::exp(-x / s)));
}

float logisticCdf(float x, float s) { return 1.0f / (1.0f + std::exp(-x / s)); }

float trimmedLogistic(float x, float s, float a, float b)
{
    return logistic(x, s) / (logisticCdf(b, s) - logisticCdf(a, s));
}

// Inverse CDF of the trimmed logistic.
float sampleTrimmedLogistic(float u, float s, float a, float b)
{
    float k = logisticCdf(b, s) - logisticCdf(a, s);
    float x = -s * std::log(1.0f / (u * k + logisticCdf(a, s)) - 1.0f);
    return std::clamp(x, a, b);
}

inline float phiOf(int p, float gammaO, float gammaT)
{
    return 2.0f * float(p) * gammaT - 2.0f * gammaO + float(p) * kPi;
}

// The fiber frame angles of a direction: sin/cos theta (from the normal plane), phi.
struct Angles {
    float sinTheta, cosTheta, phi;
};
inline Angles anglesOf(const glm::vec3& w)
{
    float s = std::clamp(w.x, -1.0f, 1.0f);
    return {s, safeSqrt(1.0f - s * s), std::atan2(w.z, w.y)};
}

// gamma_t and the absorption along the internal path, for a given theta_o (and h).
struct Internal {
    float gammaT;
    Rgb T;
};
inline Internal internalPath(float sinThetaO, float cosThetaO, float eta, float h,
                             const Rgb& sigmaA)
{
    float sinThetaT = sinThetaO / eta;
    float cosThetaT = safeSqrt(1.0f - sqr(sinThetaT));
    float etap = std::sqrt(std::max(eta * eta - sqr(sinThetaO), 1e-12f)) /
                 std::max(cosThetaO, 1e-7f);
    float sinGammaT = h / etap;
    float cosGammaT = safeSqrt(1.0f - sqr(sinGammaT));
    Internal in;
    in.gammaT = safeAsin(sinGammaT);
    float len = 2.0f * cosGammaT / std::max(cosThetaT, 1e-7f);
    in.T = glm::exp(-sigmaA * len);
    return in;
}

} // namespace

float hairMp(float cosThetaI, float cosThetaO, float sinThetaI, float sinThetaO, float v)
{
    float a = cosThetaI * cosThetaO / v;
    float b = sinThetaI * sinThetaO / v;
    if (v <= 0.1f)
        return std::exp(logBesselI0(a) - b - 1.0f / v + 0.6931f + std::log(1.0f / (2.0f * v)));
    return std::exp(-b) * besselI0(a) / (std::sinh(1.0f / v) * 2.0f * v);
}

float hairNp(float phi, int p, float s, float gammaO, float gammaT)
{
    float dphi = phi - phiOf(p, gammaO, gammaT);
    // Wrap into [-pi, pi].
    dphi = std::remainder(dphi, 2.0f * kPi);
    return trimmedLogistic(dphi, s, -kPi, kPi);
}

Rgb sigmaAFromConcentration(float eumelanin, float pheomelanin)
{
    const Rgb eu(0.419f, 0.697f, 1.37f), pheo(0.187f, 0.4f, 1.05f);
    return eumelanin * eu + pheomelanin * pheo;
}

Rgb sigmaAFromReflectance(const Rgb& c, float betaN)
{
    float d = 5.969f - 0.215f * betaN + 2.532f * sqr(betaN) - 10.73f * std::pow(betaN, 3.0f) +
              5.574f * std::pow(betaN, 4.0f) + 0.245f * std::pow(betaN, 5.0f);
    Rgb l = glm::log(glm::max(c, Rgb(1e-4f))) / d;
    return l * l;
}

HairBsdf::HairBsdf(float h, const HairMaterial& m)
    : mH(std::clamp(h, -1.0f, 1.0f)), mGammaO(safeAsin(mH)), mEta(m.eta)
{
    mSigmaA = (m.sigmaA.x >= 0.0f && m.sigmaA.y >= 0.0f && m.sigmaA.z >= 0.0f)
                  ? m.sigmaA
                  : sigmaAFromConcentration(m.eumelanin, m.pheomelanin);
    float bm = std::clamp(m.betaM, 0.01f, 1.0f), bn = std::clamp(m.betaN, 0.01f, 1.0f);
    mV[0] = sqr(0.726f * bm + 0.812f * sqr(bm) + 3.7f * std::pow(bm, 20.0f));
    mV[1] = 0.25f * mV[0];
    mV[2] = 4.0f * mV[0];
    mV[3] = mV[2];
    mS = kSqrtPiOver8 * (0.265f * bn + 1.194f * sqr(bn) + 5.372f * std::pow(bn, 22.0f));
    float alpha = m.alpha * kPi / 180.0f;
    mSin2kAlpha[0] = std::sin(alpha);
    mCos2kAlpha[0] = safeSqrt(1.0f - sqr(mSin2kAlpha[0]));
    for (int i = 1; i < 3; ++i) {
        mSin2kAlpha[i] = 2.0f * mCos2kAlpha[i - 1] * mSin2kAlpha[i - 1];
        mCos2kAlpha[i] = sqr(mCos2kAlpha[i - 1]) - sqr(mSin2kAlpha[i - 1]);
    }
}

std::array<Rgb, 4> HairBsdf::attenuation(float cosThetaO, const Rgb& T) const
{
    std::array<Rgb, 4> ap;
    float cosGammaO = safeSqrt(1.0f - mH * mH);
    float f = fresnelDielectric(cosThetaO * cosGammaO, mEta);
    ap[0] = Rgb(f);
    ap[1] = sqr(1.0f - f) * T;
    ap[2] = ap[1] * T * f;
    ap[3] = ap[2] * f * T / (Rgb(1.0f) - T * f);
    return ap;
}

Rgb HairBsdf::lobeAttenuation(int p, float cosThetaO) const
{
    cosThetaO = std::clamp(cosThetaO, 0.0f, 1.0f);
    float sinThetaO = safeSqrt(1.0f - sqr(cosThetaO));
    Internal in = internalPath(sinThetaO, cosThetaO, mEta, mH, mSigmaA);
    return attenuation(cosThetaO, in.T)[std::size_t(std::clamp(p, 0, kPMax))];
}

void HairBsdf::tilt(int p, float sinThetaO, float cosThetaO, float& sinOp, float& cosOp) const
{
    if (p == 0) {   // R: -2 alpha
        sinOp = sinThetaO * mCos2kAlpha[1] - cosThetaO * mSin2kAlpha[1];
        cosOp = cosThetaO * mCos2kAlpha[1] + sinThetaO * mSin2kAlpha[1];
    } else if (p == 1) {   // TT: +alpha
        sinOp = sinThetaO * mCos2kAlpha[0] + cosThetaO * mSin2kAlpha[0];
        cosOp = cosThetaO * mCos2kAlpha[0] - sinThetaO * mSin2kAlpha[0];
    } else if (p == 2) {   // TRT: +4 alpha
        sinOp = sinThetaO * mCos2kAlpha[2] + cosThetaO * mSin2kAlpha[2];
        cosOp = cosThetaO * mCos2kAlpha[2] - sinThetaO * mSin2kAlpha[2];
    } else {
        sinOp = sinThetaO;
        cosOp = cosThetaO;
    }
    cosOp = std::abs(cosOp);
}

Rgb HairBsdf::evalCos(const glm::vec3& wo, const glm::vec3& wi) const
{
    Angles o = anglesOf(wo), i = anglesOf(wi);
    Internal in = internalPath(o.sinTheta, o.cosTheta, mEta, mH, mSigmaA);
    float phi = i.phi - o.phi;
    std::array<Rgb, 4> ap = attenuation(o.cosTheta, in.T);
    Rgb sum(0.0f);
    for (int p = 0; p < kPMax; ++p) {
        float sinOp, cosOp;
        tilt(p, o.sinTheta, o.cosTheta, sinOp, cosOp);
        sum += hairMp(i.cosTheta, cosOp, i.sinTheta, sinOp, mV[p]) * ap[p] *
               hairNp(phi, p, mS, mGammaO, in.gammaT);
    }
    sum += hairMp(i.cosTheta, o.cosTheta, i.sinTheta, o.sinTheta, mV[kPMax]) * ap[kPMax] /
           (2.0f * kPi);
    return sum;
}

Rgb HairBsdf::eval(const glm::vec3& wo, const glm::vec3& wi) const
{
    float c = std::abs(wi.z);
    return c > 0.0f ? evalCos(wo, wi) / c : Rgb(0.0f);
}

std::array<float, 4> HairBsdf::lobePdf(float cosThetaO) const
{
    float sinThetaO = safeSqrt(1.0f - sqr(cosThetaO));
    Internal in = internalPath(sinThetaO, cosThetaO, mEta, mH, mSigmaA);
    std::array<Rgb, 4> ap = attenuation(cosThetaO, in.T);
    std::array<float, 4> pdf;
    float total = 0.0f;
    for (int p = 0; p <= kPMax; ++p) total += (pdf[p] = luminance(ap[p]));
    for (int p = 0; p <= kPMax; ++p) pdf[p] = total > 0.0f ? pdf[p] / total : 0.25f;
    return pdf;
}

float HairBsdf::pdf(const glm::vec3& wo, const glm::vec3& wi) const
{
    Angles o = anglesOf(wo), i = anglesOf(wi);
    Internal in = internalPath(o.sinTheta, o.cosTheta, mEta, mH, mSigmaA);
    std::array<float, 4> lp = lobePdf(o.cosTheta);
    float phi = i.phi - o.phi;
    float pdf = 0.0f;
    for (int p = 0; p < kPMax; ++p) {
        float sinOp, cosOp;
        tilt(p, o.sinTheta, o.cosTheta, sinOp, cosOp);
        pdf += hairMp(i.cosTheta, cosOp, i.sinTheta, sinOp, mV[p]) * lp[p] *
               hairNp(phi, p, mS, mGammaO, in.gammaT);
    }
    pdf += hairMp(i.cosTheta, o.cosTheta, i.sinTheta, o.sinTheta, mV[kPMax]) * lp[kPMax] /
           (2.0f * kPi);
    return pdf;
}

HairSample HairBsdf::sample(const glm::vec3& wo, const std::array<float, 4>& u) const
{
    Angles o = anglesOf(wo);
    std::array<float, 4> lp = lobePdf(o.cosTheta);
    // Choose the lobe with u[0].
    int p = 0;
    float u0 = u[0];
    for (; p < kPMax; ++p) {
        if (u0 < lp[p]) break;
        u0 -= lp[p];
    }
    float sinOp, cosOp;
    tilt(p, o.sinTheta, o.cosTheta, sinOp, cosOp);
    // Longitude: invert M_p's CDF (d'Eon et al. 2011, pbrt-v3 eq. 9.53).
    float v = mV[p];
    float u2 = std::max(u[2], 1e-5f);
    float cosTheta = 1.0f + v * std::log(u2 + (1.0f - u2) * std::exp(-2.0f / v));
    float sinTheta = safeSqrt(1.0f - sqr(cosTheta));
    float cosPhi = std::cos(2.0f * kPi * u[3]);
    float sinThetaI = -cosTheta * sinOp + sinTheta * cosPhi * cosOp;
    float cosThetaI = safeSqrt(1.0f - sqr(sinThetaI));
    // Azimuth: the trimmed logistic around Phi(p), uniform for the residual.
    Internal in = internalPath(o.sinTheta, o.cosTheta, mEta, mH, mSigmaA);
    float dphi = p < kPMax ? phiOf(p, mGammaO, in.gammaT) +
                                 sampleTrimmedLogistic(u[1], mS, -kPi, kPi)
                           : 2.0f * kPi * u[1];
    float phiI = o.phi + dphi;
    HairSample s;
    s.wi = glm::vec3(sinThetaI, cosThetaI * std::cos(phiI), cosThetaI * std::sin(phiI));
    s.pdf = pdf(wo, s.wi);
    s.f = evalCos(wo, s.wi);
    return s;
}

} // namespace hairmesh
