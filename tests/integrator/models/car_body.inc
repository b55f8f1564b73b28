/* The paper's vehicle (shared/VEHICLE.md: 15 states, spatial in s, Pacejka with
 * combined slip, four wheels, suspension roll/pitch), written over the operations of
 * type T: instantiated by car_model.c for double and for dual numbers. A stand-in for
 * models/vehicle.rti until the generator's model pipeline produces it.
 * x = ey, epsi, vx, vy, dpsi, r, p, wx, wy, om_fl, om_fr, om_rl, om_rr, delta, t
 * u = ddelta, Ta, Tb_fl, Tb_fr, Tb_rl, Tb_rr, uL, uU (slacks: no dynamics); p = mu */
{
    static const double m = 1093.3, a = 1.156, b = 1.423, c = 0.69, h = 0.575;
    static const double Ix = 207.3, Iy = 1565.8, Iz = 1791.6;
    static const double kf = 24453, kr = 19636, Df = 1786, Dr = 1649, Re = 0.344, Iw = 1.7;
    static const double g = 9.81, rho = 1.2, CdA = 0.6, eps = 0.3;
    static const double Cx = 1.6411, Dx = 1.1739, Ex = 0.46403, Bx = 11.58;
    static const double Cy = 1.3507, Dy = 1.0489, Ey = -0.0074722, By = 15.47;
    static const double rBx1 = 13.276, rBx2 = -13.778, rCx1 = 1.2568;
    static const double rBy1 = 7.1433, rBy2 = 9.1916, rBy3 = -0.027856, rCy1 = 1.0719;
    const double xw[4] = {a, a, -b, -b}, yw[4] = {c, -c, c, -c};
    const double kw[4] = {kf, kf, kr, kr}, Dw[4] = {Df, Df, Dr, Dr};
    const double Fzr[4] = {m * g * b / (2 * (a + b)), m * g * b / (2 * (a + b)),
                           m * g * a / (2 * (a + b)), m * g * a / (2 * (a + b))};
    T vx = X[2], vy = X[3], dpsi = X[4], r = X[5], pp = X[6], wx = X[7], wy = X[8];
    T delta = X[13], mu = PAR[0];
    T sumFx = T_C(0), sumFy = T_C(0), yaw = T_C(0), Fl[4], Fx[4], Fy[4];
    T sdot, Ta_w[4], FD, Troll, Tpitch, omsum;
    int w;
    for (w = 0; w < 4; ++w) {
        T vwx = T_SUB(vx, T_SCALE(dpsi, yw[w])), vwy = T_ADD(vy, T_SCALE(dpsi, xw[w]));
        T cd = w < 2 ? T_COS(delta) : T_C(1), sd = w < 2 ? T_SIN(delta) : T_C(0);
        T vl = T_ADD(T_MUL(vwx, cd), T_MUL(vwy, sd));
        T vc = T_SUB(T_MUL(vwy, cd), T_MUL(vwx, sd));
        T den = T_SQRT(T_ADDC(T_MUL(vl, vl), eps * eps));
        T alpha = T_SCALE(T_ATAN(T_DIV(vc, den)), -1.0);
        T kappa = T_DIV(T_SUB(T_SCALE(X[9 + w], Re), vl), den);
        T dz = T_SUB(T_SCALE(T_MUL(T_SIN(r), T_COS(pp)), yw[w]), T_SCALE(T_SIN(pp), xw[w]));
        T ddz = T_SUB(T_SCALE(wx, yw[w]), T_SCALE(wy, xw[w]));
        T Fz = T_ADDC(T_SCALE(T_ADD(T_SCALE(dz, kw[w]), T_SCALE(ddz, Dw[w])), -1.0), Fzr[w]);
        T bk = T_SCALE(kappa, Bx), ba = T_SCALE(alpha, By);
        T Fx0 = T_MUL(T_SCALE(T_MUL(mu, Fz), Dx),
                      T_SIN(T_SCALE(T_ATAN(T_SUB(bk, T_SCALE(T_SUB(bk, T_ATAN(bk)), Ex))), Cx)));
        T Fy0 = T_MUL(T_SCALE(T_MUL(mu, Fz), Dy),
                      T_SIN(T_SCALE(T_ATAN(T_SUB(ba, T_SCALE(T_SUB(ba, T_ATAN(ba)), Ey))), Cy)));
        T Bxa = T_SCALE(T_COS(T_ATAN(T_SCALE(kappa, rBx2))), rBx1);
        T Byk = T_SCALE(T_COS(T_ATAN(T_SCALE(T_ADDC(alpha, -rBy3), rBy2))), rBy1);
        T Fc;
        Fl[w] = T_MUL(Fx0, T_COS(T_SCALE(T_ATAN(T_MUL(Bxa, alpha)), rCx1)));
        Fc = T_MUL(Fy0, T_COS(T_SCALE(T_ATAN(T_MUL(Byk, kappa)), rCy1)));
        Fx[w] = T_SUB(T_MUL(Fl[w], cd), T_MUL(Fc, sd));
        Fy[w] = T_ADD(T_MUL(Fl[w], sd), T_MUL(Fc, cd));
        sumFx = T_ADD(sumFx, Fx[w]);
        sumFy = T_ADD(sumFy, Fy[w]);
        yaw = T_ADD(yaw, T_SUB(T_SCALE(Fy[w], xw[w]), T_SCALE(Fx[w], yw[w])));
    }
    omsum = T_ADD(X[11], X[12]);
    Ta_w[0] = T_C(0);
    Ta_w[1] = T_C(0);
    Ta_w[2] = T_DIV(T_MUL(U[1], X[12]), omsum);
    Ta_w[3] = T_DIV(T_MUL(U[1], X[11]), omsum);
    FD = T_SCALE(T_MUL(vx, T_SQRT(T_ADDC(T_MUL(vx, vx), 0.01))), -0.5 * rho * CdA);
    Troll = T_ADD(T_SCALE(T_ADD(T_SCALE(T_SIN(r), (kf + kr) * c * c), T_SCALE(wx, (Df + Dr) * c * c)), -2.0),
                  T_SCALE(sumFy, h));
    Tpitch = T_SUB(T_SCALE(T_ADD(T_SCALE(T_SIN(pp), kf * a * a + kr * b * b),
                                 T_SCALE(wy, Df * a * a + Dr * b * b)), -2.0),
                   T_SCALE(sumFx, h));
    sdot = T_SUB(T_MUL(vx, T_COS(X[1])), T_MUL(vy, T_SIN(X[1])));
    F[0] = T_ADD(T_MUL(vx, T_SIN(X[1])), T_MUL(vy, T_COS(X[1])));
    F[1] = dpsi;
    F[2] = T_ADD(T_MUL(vy, dpsi), T_SCALE(T_ADD(sumFx, FD), 1 / m));
    F[3] = T_ADD(T_SCALE(T_MUL(vx, dpsi), -1.0), T_SCALE(sumFy, 1 / m));
    F[4] = T_SCALE(yaw, 1 / Iz);
    F[5] = wx;
    F[6] = wy;
    F[7] = T_SCALE(Troll, 1 / Ix);
    F[8] = T_SCALE(Tpitch, 1 / Iy);
    for (w = 0; w < 4; ++w)
        F[9 + w] = T_SCALE(T_SUB(T_ADD(Ta_w[w], U[2 + w]), T_SCALE(Fl[w], Re)), 1 / Iw);
    F[13] = U[0];
    F[14] = T_C(1);
    for (w = 0; w < 15; ++w)
        F[w] = T_DIV(F[w], sdot);
}
