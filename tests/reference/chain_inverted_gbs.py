#!/usr/bin/env python3
"""40-digit reference of Theta for a chain under its unique linear design, by extrapolated
midpoint (Gragg-Bulirsch-Stoer, 14 stages, order 28) in mpmath, independent of numpy/scipy.

Default case: the inverted double chain l = (10, 10) m, m = (1, 1) kg, d = 0.2 m, tf = 6 s,
design poly:11 (docs/theory.md (T7.9)), the forcing P(D) z at 40 digits (chain_reference.py's
design()). 60 macro steps give Theta = 0.2757908239977778694349901 deg with every extrapolation
difference below 5e-36; 120 steps agree to all printed digits.

Run: python3 tests/reference/chain_inverted_gbs.py [L1,L2 inverted|hanging D TF [STEPS]]
(needs mpmath only; about 5 s).
"""
import sys, mpmath

import os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import chain_reference as cr  # its 40-digit design() and polynomial helpers
mpmath.mp.dps = 40
l=[10.0,10.0]; m=[1.0,1.0]; sigma=1; d=0.2; tf=6.0
if len(sys.argv)>1:
    l=[float(x) for x in sys.argv[1].split(',')]; m=[1.0]*len(l)
    sigma = 1 if sys.argv[2]=='inverted' else -1
    d=float(sys.argv[3]); tf=float(sys.argv[4])
terms, p_s, c_n = cr.design(l, m, sigma, d, tf)
n=len(l)
L=[mpmath.mpf(str(v)) for v in l]; M=[mpmath.mpf(str(v)) for v in m]; G=mpmath.mpf('9.81')
TF=mpmath.mpf(str(tf))
def mu(i,j): return sum(M[max(i,j):])
def accel(t):
    tau=t/TF
    if tau<=0 or tau>=1: return mpmath.mpf(0)
    return sum(c*cr.poly_val(p,tau) for c,p in terms)
def f(t,y):
    th=y[:n]; w=y[n:]
    u=accel(t)
    A=mpmath.matrix(n,n); b=mpmath.matrix(n,1)
    for i in range(n):
        s=sigma*mu(i,i)*G*L[i]*mpmath.sin(th[i]) - mu(i,i)*L[i]*mpmath.cos(th[i])*u
        for j in range(n):
            A[i,j]=mu(i,j)*L[i]*L[j]*mpmath.cos(th[i]-th[j])
            s-= mu(i,j)*L[i]*L[j]*mpmath.sin(th[i]-th[j])*w[j]**2
        b[i]=s
    acc=mpmath.lu_solve(A,b)
    return list(w)+[acc[i] for i in range(n)]
def midpoint(t,y,H,k):
    h=H/k
    z0=y; fz=f(t,z0)
    z1=[a+h*b for a,b in zip(z0,fz)]
    for i in range(1,k):
        fz=f(t+i*h,z1)
        z2=[a+2*h*b for a,b in zip(z0,fz)]
        z0,z1=z1,z2
    fz=f(t+H,z1)
    return [(a+b+h*c)/2 for a,b,c in zip(z0,z1,fz)]
def gbs(t,y,H,K=14):
    ns=[2*(i+1) for i in range(K)]
    T=[]
    for i,nk in enumerate(ns):
        T.append([midpoint(t,y,H,nk)])
        for j in range(1,i+1):
            r=(mpmath.mpf(ns[i])/ns[i-j])**2
            T[i].append([a+(a-b)/(r-1) for a,b in zip(T[i][j-1],T[i-1][j-1])])
    return T[-1][-1], max(abs(a-b) for a,b in zip(T[-1][-1],T[-2][-2]))
steps=int(sys.argv[5]) if len(sys.argv)>5 else 60
H=TF/steps
y=[mpmath.mpf(0)]*(2*n); t=mpmath.mpf(0); errmax=0
for s in range(steps):
    y,e=gbs(t,y,H); t+=H; errmax=max(errmax,e)
th=[float(v) for v in y[:n]]; w=[float(v) for v in y[n:]]
# energy at 40 digits
e=mpmath.mpf(0)
for i in range(n):
    for j in range(n):
        e+=mpmath.mpf(1)/2*mu(i,j)*L[i]*L[j]*mpmath.cos(y[i]-y[j])*y[n+i]*y[n+j]
    e+=G*mu(i,i)*L[i]*(1-mpmath.cos(y[i]))
moment=0; h=0
for k in range(n):
    h+=L[k]; moment+=M[k]*h
rad=e/(2*G*moment)
theta=mpmath.degrees(2*mpmath.asin(mpmath.sqrt(rad)))
print("steps",steps,"errmax",mpmath.nstr(errmax,3))
print("theta_final", th, "theta_dot_final", w)
print("Theta_deg", mpmath.nstr(theta,25))
