//! The SVG canvas: the one place that writes SVG markup. Pictures and plots
//! describe what to draw (element names, attribute values already formatted
//! to the precision they want, text); the canvas writes the elements, one
//! a line, escapes text, and nests documents and groups.

use std::fmt::{Display, Write as _};

/// Most elements a picture draws one by one. resvg's parser refuses a
/// document of more than 1,000,000 nodes ("nodes limit reached"); a packing
/// that would need more than this many is drawn simply instead, its
/// particles as one path per colour.
pub const MAX_ELEMENTS: usize = 200_000;

/// An attribute list: names and values.
pub type Attrs<'a> = [(&'a str, &'a dyn Display)];

/// An SVG document being written.
#[derive(Default)]
pub struct Canvas {
    out: String,
    /// Elements opened and not yet closed, innermost last.
    open: Vec<&'static str>,
}

/// Escapes text for SVG.
fn xml(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

impl Canvas {
    /// A document `width` × `height` (its view box the same), with `attrs`
    /// (fonts, ...) on the root element.
    pub fn new(width: &dyn Display, height: &dyn Display, attrs: &Attrs) -> Canvas {
        let mut canvas = Canvas::default();
        canvas.begin_svg(
            &[("width", width), ("height", height), ("viewBox", &format!("0 0 {width} {height}"))],
            attrs,
        );
        canvas
    }

    fn tag(&mut self, name: &str, attrs: &Attrs) {
        let _ = write!(self.out, "<{name}");
        for (key, value) in attrs {
            let _ = write!(self.out, " {key}=\"{value}\"");
        }
    }

    /// Opens an `<svg>` element: the document, or a nested one placed by
    /// `place` (`x`, `y`, `width`, `height`, `viewBox`).
    pub fn begin_svg(&mut self, place: &Attrs, attrs: &Attrs) {
        if self.open.is_empty() {
            self.out.push_str("<svg xmlns=\"http://www.w3.org/2000/svg\"");
        } else {
            self.out.push_str("<svg");
        }
        for (key, value) in place.iter().chain(attrs) {
            let _ = write!(self.out, " {key}=\"{value}\"");
        }
        self.out.push_str(">\n");
        self.open.push("svg");
    }

    /// An element without content, e.g. `leaf("circle", &[("r", &3)])`.
    pub fn leaf(&mut self, name: &str, attrs: &Attrs) {
        self.tag(name, attrs);
        self.out.push_str("/>\n");
    }

    /// An element holding text (escaped).
    pub fn text(&mut self, name: &str, attrs: &Attrs, text: &str) {
        self.tag(name, attrs);
        let _ = writeln!(self.out, ">{}</{name}>", xml(text));
    }

    /// An element with a tooltip: `<name ...><title>tip</title></name>`.
    pub fn with_title(&mut self, name: &str, attrs: &Attrs, tip: &str) {
        self.tag(name, attrs);
        let _ = writeln!(self.out, "><title>{}</title></{name}>", xml(tip));
    }

    /// Opens a container element (`g`, `defs`, `clipPath`); close it with [`Canvas::end`].
    pub fn begin(&mut self, name: &'static str, attrs: &Attrs) {
        self.tag(name, attrs);
        self.out.push_str(">\n");
        self.open.push(name);
    }

    /// Closes the innermost open element.
    pub fn end(&mut self) {
        if let Some(name) = self.open.pop() {
            let _ = writeln!(self.out, "</{name}>");
        }
    }

    /// Closes every open element and returns the document.
    pub fn finish(mut self) -> String {
        while !self.open.is_empty() {
            self.end();
        }
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_nest_and_text_is_escaped() {
        let mut c = Canvas::new(&10, &20, &[("font-size", &12)]);
        c.begin("g", &[("clip-path", &"url(#a)")]);
        c.leaf("circle", &[("cx", &format!("{:.2}", 1.0)), ("r", &3)]);
        c.text("text", &[("x", &1)], "a < b & c");
        c.end();
        c.with_title("rect", &[("width", &1)], "tip");
        let svg = c.finish();
        assert_eq!(
            svg,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"20\" viewBox=\"0 0 10 20\" font-size=\"12\">\n\
             <g clip-path=\"url(#a)\">\n<circle cx=\"1.00\" r=\"3\"/>\n<text x=\"1\">a &lt; b &amp; c</text>\n</g>\n\
             <rect width=\"1\"><title>tip</title></rect>\n</svg>\n"
        );
    }
}
