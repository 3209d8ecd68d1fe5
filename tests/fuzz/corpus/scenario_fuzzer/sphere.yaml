material: neoprene_50a
object: sphere:20
