/* fig.h - one function per figure (fig_*.c), listed in list.c; each
   computes its figure, appends the SVG document to svg and books the
   paper's statements about it (figures.h). */
#ifndef COLIMPACT_FIG_H
#define COLIMPACT_FIG_H

#include "figures.h"

int fig_02(fig_book *b, strbuf *svg);
int fig_03(fig_book *b, strbuf *svg);
int fig_04(fig_book *b, strbuf *svg);
int fig_05(fig_book *b, strbuf *svg);
int fig_06(fig_book *b, strbuf *svg);
int fig_07(fig_book *b, strbuf *svg);
int fig_08(fig_book *b, strbuf *svg);
int fig_09(fig_book *b, strbuf *svg);
int fig_10(fig_book *b, strbuf *svg);
int fig_11(fig_book *b, strbuf *svg);
int fig_12(fig_book *b, strbuf *svg);
int fig_13(fig_book *b, strbuf *svg);
int fig_14(fig_book *b, strbuf *svg);
int fig_15(fig_book *b, strbuf *svg);

#endif
