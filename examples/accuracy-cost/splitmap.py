#!/usr/bin/env python3
"""Exact steady R = <c^4>/<c^2>^2 of the Strang-split scheme F(dt/2) C(dt) F(dt/2)
for Maxwell molecules under white noise (infinite N): both sub-flows are exact maps
on (m2, m4).  Usage: splitmap.py d sigma alpha D dt [dt ...]"""
import math, sys

def beta(d, s):
    if d == 1: return 1.0
    return math.gamma(d/2)*math.gamma((s+1)/2)/(math.sqrt(math.pi)*math.gamma((s+d)/2))

def coeffs(d, sigma, alpha):
    p = (1+alpha)/2; q = 1-p
    B2, B4 = beta(d, sigma+2), beta(d, sigma+4)
    l2 = 2*p*q*B2
    A = 2*p*(1+q)*B2 - 2*p*p*(1+q*q)*B4
    B = 2*p*p*B2 + (4*p*p/d)*(B2-B4) - 2*p*p*B4*(1-q*q*(1+2/d))
    return l2, A, B

def split_R(d, sigma, alpha, D, dt, n=20000):
    l2, A, B = coeffs(d, sigma, alpha)
    m2, m4 = d/2, d/2*d/2*(d+2)/d
    def noise(m2, m4, tau):
        s = 2*D*tau
        return m2 + d*s, m4 + 2*(d+2)*s*m2 + d*(d+2)*s*s
    for _ in range(n):
        m2, m4 = noise(m2, m4, dt/2)
        e2, eA = math.exp(-l2*dt), math.exp(-A*dt)
        m4 = m4*eA + B*m2*m2*(math.exp(-2*l2*dt)-eA)/(A-2*l2)
        m2 = m2*e2
        m2, m4 = noise(m2, m4, dt/2)
    return m4/(m2*m2)

if __name__ == "__main__":
    d, sigma, alpha, D = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
    l2, A, B = coeffs(d, sigma, alpha)
    Rex = (B + 2*(d+2)*l2/d)/A
    print("dt\tR_split\tR_exact\terr")
    for a in sys.argv[5:]:
        dt = float(a); R = split_R(d, sigma, alpha, D, dt, n=max(2000, int(200/(dt*0.125))))
        print(f"{dt:g}\t{R:.7f}\t{Rex:.7f}\t{R-Rex:.3e}")
