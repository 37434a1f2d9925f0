# Add to every non-empty glyph a zero-area contour at the origin, so a renderer that drops the
# left side bearing (plotters' ab_glyph backend draws glyphs from their bounding box) still
# places the glyph correctly: the bounding box then starts at x = 0.
import sys
from fontTools.ttLib import TTFont
from fontTools.pens.ttGlyphPen import TTGlyphPen
from fontTools.pens.recordingPen import DecomposingRecordingPen
f = TTFont(sys.argv[1])
gs = f.getGlyphSet(); glyf = f['glyf']
for name in f.getGlyphOrder():
    g = glyf[name]
    if g.numberOfContours == 0:
        continue
    rec = DecomposingRecordingPen(gs); gs[name].draw(rec)
    pen = TTGlyphPen(None)
    rec.replay(pen)
    pen.moveTo((0, 0)); pen.lineTo((0, 1)); pen.lineTo((0, 0)); pen.closePath()
    new = pen.glyph()
    new.recalcBounds(glyf)
    glyf[name] = new
    adv, _ = f['hmtx'][name]
    f['hmtx'][name] = (adv, min(0, new.xMin))
f.save(sys.argv[2])
