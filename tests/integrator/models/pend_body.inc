/* x = p, theta, v, omega; u = F; par = m (pole mass) */
{
    static const double M = 1.0, l = 0.8, g = 9.81;
    T m = PAR[0], s = T_SIN(X[1]), c = T_COS(X[1]), om2 = T_MUL(X[3], X[3]);
    T den = T_ADDC(T_SUB(m, T_MUL(m, T_MUL(c, c))), M);
    F[0] = X[2];
    F[1] = X[3];
    F[2] = T_DIV(T_ADD(T_SUB(T_MUL(T_SCALE(T_MUL(m, s), g), c), T_SCALE(T_MUL(T_MUL(m, s), om2), l)), U[0]), den);
    F[3] = T_DIV(T_ADD(T_SUB(T_MUL(U[0], c), T_SCALE(T_MUL(T_MUL(m, c), T_MUL(s, om2)), l)),
                       T_SCALE(T_MUL(T_ADDC(m, M), s), g)), T_SCALE(den, l));
}
