//! The 3-D trajectory view of an HTML report (feature `html`): the path in north, east and
//! depth (depth drawn down), the reference depth along it, the path's shadow on the deepest
//! level, and the vehicle's attitude (φ, θ, ψ) at a time a slider or a play button chooses.
//! Drag to turn the view, wheel to zoom, double-click to reset.
//!
//! Drawn by the page's own script on a 2-D canvas (no WebGL: it opens in any browser and in a
//! headless one without a GPU). After its first frame the page sets
//! `data-trajectory="drawn"` on `<body>`, which a headless browser's `--dump-dom` shows.

use crate::html::{display, escape, kept_indices};

/// Most samples of the path the page carries; longer runs are decimated (every k-th sample
/// and the last), as the charts are.
pub const MAX_SAMPLES: usize = 4_000;

/// A run's path and attitude (SI units, radians; NED: x north, y east, z depth positive down).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HtmlTrajectory {
    /// Title above the view.
    pub title: String,
    /// Time \[s\].
    pub t: Vec<f64>,
    /// North \[m\].
    pub x: Vec<f64>,
    /// East \[m\].
    pub y: Vec<f64>,
    /// Depth \[m\] (positive down).
    pub z: Vec<f64>,
    /// Reference depth \[m\], if the run has one.
    pub z_d: Option<Vec<f64>>,
    /// Roll φ \[rad\].
    pub phi: Vec<f64>,
    /// Pitch θ \[rad\].
    pub theta: Vec<f64>,
    /// Heading ψ \[rad\].
    pub psi: Vec<f64>,
    /// Vehicle length \[m\] the body is drawn with (at least a twelfth of the scene, so that
    /// it stays visible on a long path).
    pub length: f64,
}

impl HtmlTrajectory {
    /// Samples kept: every k-th and the last, at most [`MAX_SAMPLES`].
    fn kept(&self) -> Vec<usize> {
        let n = [
            &self.t,
            &self.x,
            &self.y,
            &self.z,
            &self.phi,
            &self.theta,
            &self.psi,
        ]
        .iter()
        .map(|v| v.len())
        .min()
        .unwrap_or(0);
        kept_indices(n, MAX_SAMPLES)
    }

    /// The view's data as a JSON object (non-finite values as `null`, the others for display).
    fn data_json(&self) -> String {
        let idx = self.kept();
        let arr = |v: &[f64]| {
            let cells: Vec<String> = idx
                .iter()
                .map(|&i| match v.get(i) {
                    Some(x) if x.is_finite() => format!("{}", display(*x)),
                    _ => "null".into(),
                })
                .collect();
            format!("[{}]", cells.join(","))
        };
        let z_d = self.z_d.as_deref().map_or_else(|| "null".into(), arr);
        format!(
            "{{\"t\":{},\"x\":{},\"y\":{},\"z\":{},\"zd\":{z_d},\"phi\":{},\"theta\":{},\"psi\":{},\"length\":{}}}",
            arr(&self.t),
            arr(&self.x),
            arr(&self.y),
            arr(&self.z),
            arr(&self.phi),
            arr(&self.theta),
            arr(&self.psi),
            if self.length.is_finite() && self.length > 0.0 {
                self.length
            } else {
                1.0
            },
        )
    }

    /// The view as an HTML fragment: the canvas, its controls and its script; `id` must be
    /// unique in the page.
    pub fn render(&self, id: &str) -> String {
        format!(
            "<h2>{title}</h2>\n<div class=\"traj\" id=\"{id}-box\">\
<canvas id=\"{id}\" width=\"1100\" height=\"560\" style=\"width:100%;max-width:1100px;touch-action:none;cursor:grab;border:1px solid #ddd\"></canvas>\n\
<div class=\"traj-controls\"><button type=\"button\" id=\"{id}-play\">▶ play</button> \
<input type=\"range\" id=\"{id}-time\" min=\"0\" max=\"0\" value=\"0\" style=\"width:55%\" aria-label=\"time\"> \
<select id=\"{id}-speed\" aria-label=\"playback speed\"><option value=\"1\">1×</option><option value=\"5\">5×</option>\
<option value=\"20\" selected>20×</option><option value=\"50\">50×</option></select> \
<select id=\"{id}-zscale\" aria-label=\"depth scale\"><option value=\"1\">depth ×1</option>\
<option value=\"auto\" selected>depth auto</option></select> \
<span id=\"{id}-read\" style=\"font-variant-numeric:tabular-nums\"></span></div>\n\
<p class=\"note\">Drag to turn the view, wheel to zoom, double-click to reset. Depth is drawn \
down, stretched (depth ×k) so that a dive shows on a long track, or at 1:1; the grey line is the path's shadow on its deepest level, the dashed line the reference \
depth along the path. The vehicle (nose marked) shows φ, θ, ψ at the chosen time; it is drawn \
at least a twelfth of the scene long, so not to scale on long paths.</p></div>\n\
<script>\n(function(){{var D={data};var ID=\"{id}\";\n{SCRIPT}\n}})();\n</script>\n",
            title = escape(&self.title),
            data = self.data_json(),
        )
    }
}

/// The view's script (ES5, no libraries): orthographic projection of NED with a turntable
/// camera; `D` holds the data and `ID` the canvas id.
const SCRIPT: &str = r##"
var cv=document.getElementById(ID),ctx=cv.getContext('2d');
if(!ctx){throw new Error('trajectory view: no 2-D canvas');}
var slider=document.getElementById(ID+'-time'),play=document.getElementById(ID+'-play');
var speedSel=document.getElementById(ID+'-speed'),read=document.getElementById(ID+'-read');
var n=D.t.length;slider.max=String(Math.max(n-1,0));
function ok(v){return v!==null&&isFinite(v);}
var lo=[Infinity,Infinity,Infinity],hi=[-Infinity,-Infinity,-Infinity];
function grow(a,b,c){var p=[a,b,c];for(var j=0;j<3;j++){if(ok(p[j])){lo[j]=Math.min(lo[j],p[j]);hi[j]=Math.max(hi[j],p[j]);}}}
for(var i=0;i<n;i++){grow(D.x[i],D.y[i],D.z[i]);if(D.zd){grow(D.x[i],D.y[i],D.zd[i]);}}
if(!(lo[0]<=hi[0])){lo=[0,0,0];hi=[1,1,1];}
var c0=[(lo[0]+hi[0])/2,(lo[1]+hi[1])/2,(lo[2]+hi[2])/2];
var hspan=Math.max(hi[0]-lo[0],hi[1]-lo[1]),dspan=hi[2]-lo[2];
// Depth exaggeration: a 20 m dive along a 2 km track would be a flat line at 1:1; a depth
// held to millimetres is not stretched into a dive (the span counts as at least 1 m).
var zsel=document.getElementById(ID+'-zscale'),ezAuto=1;
if(dspan>0){var want=0.35*hspan/Math.max(dspan,1);[1,2,5,10,20,50,100,200,500,1000].forEach(function(v){if(v<=want){ezAuto=v;}});}
zsel.options[1].textContent='depth ×'+ezAuto+' (auto)';
var ez=ezAuto,R=1,L=1;
function scale(){ez=zsel.value==='1'?1:ezAuto;R=Math.max(hspan,dspan*ez,2*D.length)/2;L=Math.max(D.length,R/6);}
scale();
var view={az:-0.7,el:0.45,zoom:1};var k=n-1,playing=false,last=null;
function P(nn,ee,dd,off){
  var X=ee-c0[1],Y=nn-c0[0],Z=-((dd-c0[2])*ez+(off||0));
  var ca=Math.cos(view.az),sa=Math.sin(view.az),ce=Math.cos(view.el),se=Math.sin(view.el);
  var x1=X*ca-Y*sa,y1=X*sa+Y*ca;
  var s=view.zoom*0.42*Math.min(cv.width,cv.height)/R;
  return [cv.width/2+s*x1,cv.height/2-s*(Z*ce+y1*se)];
}
function line(pts,color,width,dash){
  ctx.beginPath();ctx.strokeStyle=color;ctx.lineWidth=width;ctx.setLineDash(dash||[]);
  var pen=false;
  for(var i=0;i<pts.length;i++){var p=pts[i];if(!p){pen=false;continue;}
    if(pen){ctx.lineTo(p[0],p[1]);}else{ctx.moveTo(p[0],p[1]);pen=true;}}
  ctx.stroke();ctx.setLineDash([]);
}
function nice(span){var s=Math.pow(10,Math.floor(Math.log(span/4)/Math.LN10));
  var m=span/4/s;return s*(m>=5?5:m>=2?2:1);}
function label(text,p,color,align){ctx.fillStyle=color||'#444';ctx.textAlign=align||'left';ctx.fillText(text,p[0],p[1]);}
function fmt(v,d){return ok(v)?v.toFixed(d):'–';}
function body(i){
  // Fossen's zyx rotation: body (x forward, y starboard, z down) to NED.
  var f=D.phi[i],th=D.theta[i],ps=D.psi[i];if(!(ok(f)&&ok(th)&&ok(ps)&&ok(D.x[i])))return;
  var cf=Math.cos(f),sf=Math.sin(f),ct=Math.cos(th),st=Math.sin(th),cp=Math.cos(ps),sp=Math.sin(ps);
  var Rm=[[cp*ct,-sp*cf+cp*st*sf,sp*sf+cp*cf*st],[sp*ct,cp*cf+sf*st*sp,-cp*sf+st*sp*cf],[-st,ct*sf,ct*cf]];
  // The body is drawn undistorted (its pitch true) at its exaggerated depth.
  function at(bx,by,bz){return P(D.x[i]+Rm[0][0]*bx+Rm[0][1]*by+Rm[0][2]*bz,
    D.y[i]+Rm[1][0]*bx+Rm[1][1]*by+Rm[1][2]*bz,D.z[i],Rm[2][0]*bx+Rm[2][1]*by+Rm[2][2]*bz);}
  var h=L/2,fin=L/7;
  line([at(-h,0,0),at(h,0,0)],'#222',5);
  line([at(-h,-fin,0),at(-h,fin,0)],'#D55E00',3);
  line([at(-h,0,-fin),at(-h,0,fin)],'#009E73',3);
  var nose=at(h,0,0);ctx.fillStyle='#CC79A7';ctx.beginPath();ctx.arc(nose[0],nose[1],5,0,2*Math.PI);ctx.fill();
}
function draw(){
  ctx.clearRect(0,0,cv.width,cv.height);ctx.font='13px system-ui,sans-serif';
  var floor=hi[2],step=nice(2*R);
  var n0=Math.floor((c0[0]-R)/step)*step,e0=Math.floor((c0[1]-R)/step)*step;
  for(var g=0;g<=Math.ceil(2*R/step)+1;g++){
    line([P(n0+g*step,e0,floor),P(n0+g*step,e0+(Math.ceil(2*R/step)+1)*step,floor)],'#e4e4e4',1);
    line([P(n0,e0+g*step,floor),P(n0+(Math.ceil(2*R/step)+1)*step,e0+g*step,floor)],'#e4e4e4',1);
  }
  var o=[n0,e0];
  line([P(o[0],o[1],floor),P(o[0]+step,o[1],floor)],'#333',2);label('N '+step+' m',P(o[0]+step,o[1],floor),'#333');
  line([P(o[0],o[1],floor),P(o[0],o[1]+step,floor)],'#333',2);label('E',P(o[0],o[1]+step,floor),'#333');
  var top=P(o[0],o[1],lo[2]),bottom=P(o[0],o[1],floor);
  line([top,bottom],'#999',1,[4,4]);
  if(Math.abs(top[1]-bottom[1])>14){label('z = '+fmt(lo[2],1)+' m',top,'#555','right');}
  label('z = '+fmt(floor,1)+' m',bottom,'#555','right');
  var shadow=[],path=[],ahead=[],ref=[];
  for(var i=0;i<n;i++){
    var good=ok(D.x[i])&&ok(D.y[i])&&ok(D.z[i]);
    shadow.push(good?P(D.x[i],D.y[i],floor):null);
    var p=good?P(D.x[i],D.y[i],D.z[i]):null;
    if(i<=k){path.push(p);}if(i>=k){ahead.push(p);}
    if(D.zd){ref.push(good&&ok(D.zd[i])?P(D.x[i],D.y[i],D.zd[i]):null);}
  }
  line(shadow,'#cccccc',2);
  if(D.zd){line(ref,'#D55E00',1.5,[6,5]);}
  line(ahead,'#9ab8d6',2);line(path,'#0072B2',2.5);
  body(k);
  read.textContent='t = '+fmt(D.t[k],1)+' s   z = '+fmt(D.z[k],2)+' m'+(D.zd?' (z_d '+fmt(D.zd[k],2)+')':'')
    +'   φ = '+fmt(D.phi[k]*180/Math.PI,1)+'°   θ = '+fmt(D.theta[k]*180/Math.PI,1)+'°   ψ = '+fmt(D.psi[k]*180/Math.PI,1)+'°';
  slider.value=String(k);
  document.body.setAttribute('data-trajectory','drawn');
}
// The playback clock tp runs on its own: frames shorter than the samples' spacing add up.
var tp=0;
function tick(now){
  if(!playing){last=null;return;}
  if(last!==null){tp+=(now-last)/1000*Number(speedSel.value);
    while(k<n-1&&D.t[k+1]<=tp){k++;}
    if(k>=n-1){playing=false;play.textContent='▶ play';}}
  last=now;draw();if(playing){requestAnimationFrame(tick);}
}
play.addEventListener('click',function(){
  if(playing){playing=false;play.textContent='▶ play';return;}
  if(k>=n-1){k=0;}tp=ok(D.t[k])?D.t[k]:0;playing=true;play.textContent='❚❚ pause';requestAnimationFrame(tick);
});
slider.addEventListener('input',function(){k=Number(slider.value);tp=ok(D.t[k])?D.t[k]:0;draw();});
zsel.addEventListener('change',function(){scale();draw();});
var drag=null;
cv.addEventListener('pointerdown',function(e){drag=[e.clientX,e.clientY,view.az,view.el];cv.setPointerCapture(e.pointerId);cv.style.cursor='grabbing';});
cv.addEventListener('pointermove',function(e){if(!drag)return;
  view.az=drag[2]+(e.clientX-drag[0])*0.01;view.el=Math.max(-1.55,Math.min(1.55,drag[3]+(e.clientY-drag[1])*0.01));draw();});
cv.addEventListener('pointerup',function(){drag=null;cv.style.cursor='grab';});
cv.addEventListener('wheel',function(e){e.preventDefault();view.zoom*=Math.exp(-e.deltaY*0.001);
  view.zoom=Math.max(0.2,Math.min(50,view.zoom));draw();},{passive:false});
cv.addEventListener('dblclick',function(){view={az:-0.7,el:0.45,zoom:1};draw();});
draw();
"##;

#[cfg(test)]
mod tests {
    use super::*;

    fn turn(n: usize) -> HtmlTrajectory {
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
        HtmlTrajectory {
            title: "Trajectory <3-D>".into(),
            x: t.iter().map(|t| 10.0 * (t * 0.1).sin()).collect(),
            y: t.iter().map(|t| 10.0 * (1.0 - (t * 0.1).cos())).collect(),
            z: t.iter().map(|t| 5.0 + 0.1 * t).collect(),
            z_d: Some(vec![6.0; n]),
            phi: vec![0.0; n],
            theta: vec![-0.1; n],
            psi: t.iter().map(|t| t * 0.1).collect(),
            length: 1.6,
            t,
        }
    }

    #[test]
    fn the_view_carries_its_data_and_script_and_escapes_its_title() {
        let mut tr = turn(50);
        tr.z[3] = f64::NAN;
        let html = tr.render("traj-0");
        assert!(html.contains("<h2>Trajectory &lt;3-D&gt;</h2>"));
        assert!(html.contains("<canvas id=\"traj-0\""));
        assert!(html.contains("id=\"traj-0-time\""));
        assert!(html.contains("var ID=\"traj-0\""));
        assert!(html.contains("\"length\":1.6}"));
        // A non-finite sample is a gap (JSON null), never NaN.
        assert!(html.contains(",null,"));
        assert!(!html.contains("NaN"));
        assert!(html.contains("data-trajectory"));
        assert!(!html.contains("<script src="));
    }

    #[test]
    fn long_paths_are_decimated_keeping_the_last_sample() {
        let tr = turn(10_001);
        let kept = tr.kept();
        assert!(kept.len() <= MAX_SAMPLES + 1, "{}", kept.len());
        assert_eq!(kept.first(), Some(&0));
        assert_eq!(kept.last(), Some(&10_000));
        let json = tr.data_json();
        assert!(json.contains("1000]"), "the last time is kept");
        assert!(json.contains("\"zd\":[6,6"), "{}", &json[..200]);
        let mut no_ref = turn(3);
        no_ref.z_d = None;
        assert!(no_ref.data_json().contains("\"zd\":null"));
    }
}
