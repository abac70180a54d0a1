% An LQR gain for the two-link arm held at a pose, from the model `blockrun linearize` writes
% (diagrams/README.md, "Control design: the two-link arm"):
%
%   octave --no-gui --quiet diagrams/control/lqr_arm.m arm_held.mat
%
% reads A, B (and the state names) from the MAT-file and prints K, the gain of u = -K x that
% minimises the integral of x' Q x + u' R u for x' = A x + B u. Octave's `lqr` is in the control
% package; this solves the continuous algebraic Riccati equation
%   A' X + X A - X B R^-1 B' X + Q = 0
% itself: X = U21 / U11 from the stable invariant subspace [U11; U21] of the Hamiltonian
%   H = [A, -B R^-1 B'; -Q, -A']
% (its n eigenvalues with negative real part, moved to the top of an ordered Schur form), and
% K = R^-1 B' X.
args = argv();
if numel(args) >= 1
  file = args{1};
else
  file = 'arm_held.mat';
end
m = load(file);
A = m.A;
B = m.B;
n = rows(A);

% The weights: the joint angles' error (states q[1], q[2]) costs 100 per rad^2, the velocities'
% (qd[1], qd[2]) 1 per (rad/s)^2, the torques 0.01 per (N m)^2.
states = cellstr(m.states);
q_weight = 100;
qd_weight = 1;
Q = zeros(n);
for i = 1:n
  if strncmp(states{i}, 'qd[', 3)
    Q(i, i) = qd_weight;
  else
    Q(i, i) = q_weight;
  end
end
R = 0.01 * eye(columns(B));

H = [A, -B * (R \ B'); -Q, -A'];
[U, S] = schur(H, 'complex');
[U, S] = ordschur(U, S, real(diag(S)) < 0);
X = real(U(n+1:end, 1:n) / U(1:n, 1:n));
X = (X + X') / 2;
K = R \ (B' * X);

lambda = eig(A - B * K);
printf('states: %s\n', strjoin(states', ', '));
printf('Riccati residual |A''X + XA - XBR^-1B''X + Q|_1 / |Q|_1: %.3g\n', norm(A' * X + X * A - X * B * (R \ B') * X + Q, 1) / norm(Q, 1));
printf('closed-loop eigenvalues (A - B K):\n');
printf('  %.10g %+.10gi\n', [real(lambda), imag(lambda)]');

% K's columns in the order of the diagram's [q - q*; qd] (arm_lqr_hold.json), whatever the order
% of the model's states.
order = {'q[1]', 'q[2]', 'qd[1]', 'qd[2]'};
columns_of = cellfun(@(name) find(strcmp(states, name)), order);
K = K(:, columns_of);
printf('K (columns %s) =\n', strjoin(order, ', '));
rows_text = cell(1, rows(K));
for i = 1:rows(K)
  rows_text{i} = ['[', strjoin(arrayfun(@(v) sprintf('%.17g', v), K(i, :), 'UniformOutput', false), ', '), ']'];
end
printf('[%s]\n', strjoin(rows_text, ',\n '));
