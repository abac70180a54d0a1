% plot_mat_log(FILE [, PNG]): loads a blockrun MAT log (ToWorkspace with format "mat" or
% `blockrun --format mat`: one variable, Simulink's structure with time) and plots every column
% of signals.values against time, with the labels as legend and the sink's path as title. With
% PNG, also writes the figure there. Works in GNU Octave and in MATLAB:
%
%   build/blockrun diagrams/scara/jacobian_inverse_mat.json --out out/ji_mat
%   octave --no-gui --eval "addpath('tools'); plot_mat_log('out/ji_mat/log_q.mat', 'log_q.png')"
%
% Without a display, add graphics_toolkit('gnuplot'); before the call (Debian: octave, gnuplot
% and ghostscript for the PNG; Octave 7.3 warns that toolkit is discouraged, and draws anyway).
%
% The log itself, in either: s = load('out/ji_mat/log_q.mat'); s.log_q.time, s.log_q.signals.values.
function plot_mat_log(file, png)
  s = load(file);
  names = fieldnames(s);
  if numel(names) ~= 1
    error('plot_mat_log: %s holds %d variables; a blockrun MAT log holds one', file, numel(names));
  end
  log = s.(names{1});
  figure();
  plot(log.time, log.signals.values);
  grid on;
  xlabel('t [s]');
  legend(log.signals.labels, 'interpreter', 'none');
  title(sprintf('%s (%s)', log.blockName, names{1}), 'interpreter', 'none');
  if nargin > 1
    print(png, '-dpng');
  end
end
