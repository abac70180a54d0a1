// Everything a program embedding blockrun needs: load a diagram, register blocks, run, read logs.
#pragma once
